#!/usr/bin/env python3
"""An independent Magic Formula 6.1 (and 5.2) in Python, standard library only.

Written from the equations of Pacejka, Tire and Vehicle Dynamics (3rd ed., ch. 4)
in the form MFeval evaluates them, as listed in docs/tire-mf61.md, and not from the
C++ of tire/mf61.cpp: its own .tir reader, its own evaluation. It checks a CSV of
inputs and C++ outputs written by the gtest Mf61Reference.* (tests/tire/mf61_test.cpp):

    python3 mf61_reference.py TYRE.tir POINTS.csv

CSV columns: fz, kappa, alpha, gamma, vx, pressure, low_speed, clamp, limit, fx, fy,
mz, mx, my (the three flags 0 or 1). It prints one line

    max_rel fx=... fy=... mz=... mx=... my=... rows=N

(the largest |C++ - Python| of each output over the rows, divided by that output's
largest |value|) and exits 1 if F_x or F_y differ by more than 1e-6 of their peak or
M_z by more than 1e-4 of its peak (the accuracy asked of the MF 6.1), 2 on bad input.
"""

import csv
import math
import sys

EPS = 1e-6  # the small number of the denominators (book 4.E6a)

# ---------------------------------------------------------------------------------
# A small .tir reader: SI files only (the checks use the sample tyre and variants).
# ---------------------------------------------------------------------------------


def _strip_comment(line):
    out, quote = [], None
    for ch in line:
        if quote:
            out.append(ch)
            if ch == quote:
                quote = None
        elif ch in "'\"":
            quote = ch
            out.append(ch)
        elif ch in "$!":
            break
        else:
            out.append(ch)
    return "".join(out).strip()


def read_tir(path):
    values, strings = {}, {}
    section = ""
    with open(path, encoding="latin-1") as fh:
        for raw in fh:
            line = _strip_comment(raw.rstrip("\r\n"))
            if not line:
                continue
            if line.startswith("["):
                section = line.strip("[] ").upper()
                continue
            if "=" not in line:
                continue  # table rows of [SHAPE] and the like
            key, val = (s.strip() for s in line.split("=", 1))
            key = key.upper()
            if val[:1] in "'\"":
                strings[key] = val[1:-1]
                continue
            if section == "UNITS":
                strings[key] = val
                continue
            values[key] = float(val.replace("D", "e").replace("d", "e"))
    for unit_key, si_names in (("LENGTH", ("meter", "m", "metre")), ("FORCE", ("newton", "n")),
                               ("ANGLE", ("radians", "radian", "rad")), ("PRESSURE", ("pascal", "pa"))):
        if unit_key in strings and strings[unit_key].lower() not in si_names:
            raise SystemExit("mf61_reference.py: only SI files (%s = %s)" % (unit_key, strings[unit_key]))
    return values, strings


class Tyre:
    """The coefficients of a .tir file with the MF defaults for what it omits."""

    SCALING = ("LFZO LCX LMUX LEX LKX LHX LVX LCY LMUY LEY LKY LHY LVY LTR LRES LXAL LYKA LVYKA LS LKYC LKZC "
               "LVMX LMX LMY LGAX LGAY LGAZ").split()

    def __init__(self, path):
        values, strings = read_tir(path)
        self.v = values
        fittyp = int(values.get("FITTYP", 0))
        fmt = strings.get("PROPERTY_FILE_FORMAT", "").upper()
        self.mf52 = fittyp in (6, 21) or (fittyp == 0 and fmt == "PAC2002")
        if not self.mf52 and fittyp not in (61, 62):
            raise SystemExit("mf61_reference.py: FITTYP %d not handled" % fittyp)
        inf = float("inf")
        defaults = {"Q_RE0": 1.0, "LMUV": 0.0, "FZMIN": 0.0, "FZMAX": inf, "KPUMIN": -inf, "KPUMAX": inf,
                    "ALPMIN": -inf, "ALPMAX": inf, "CAMMIN": -inf, "CAMMAX": inf, "PRESMIN": -inf, "PRESMAX": inf}
        if self.mf52:
            defaults["PKY4"] = 2.0
        for k in self.SCALING:
            defaults[k] = 1.0
        self.defaults = defaults
        if "INFLPRES" not in values:
            values["INFLPRES"] = values.get("NOMPRES", 0.0)

    def __getattr__(self, name):
        if name.isupper() or "_" in name:
            return self.v.get(name, self.defaults.get(name, 0.0))
        raise AttributeError(name)


# ---------------------------------------------------------------------------------
# The Magic Formula
# ---------------------------------------------------------------------------------


def sign(x):
    """sgn with sgn(0) = 0."""
    return (x > 0) - (x < 0)


def sign_pos(x):
    """sgn with sgn(0) = +1 (the guards of the denominators)."""
    return -1.0 if x < 0 else 1.0


def magic(b, c, d, e, x):
    """D sin(C atan(B x - E (B x - atan(B x))))."""
    bx = b * x
    return d * math.sin(c * math.atan(bx - e * (bx - math.atan(bx))))


def weight(b, c, e, x, shift):
    """The combined-slip weighting cos(C atan(B x - E(B x - atan(B x)))) normalised at the shift."""
    def g(u):
        bu = b * u
        return math.cos(c * math.atan(bu - e * (bu - math.atan(bu))))
    return g(x + shift) / g(shift)


class Operating:
    """The operating point after the low-speed model and the clamps (docs: Input processing)."""

    def __init__(self, ty, fz, kappa, alpha, gamma, vx, pressure, low_speed, clamp, limit):
        self.limit = limit
        self.clamp = clamp
        self.vx = vx
        self.fz_unlimited = max(fz, 0.0)
        self.kappa_unlimited = kappa
        p = pressure if pressure != 0.0 else ty.INFLPRES
        self.low, self.smooth = False, 1.0
        vxlow = ty.VXLOW
        if low_speed and vxlow > 0:
            if abs(vx) <= vxlow:
                self.low = True
                self.smooth = 1.0 - 0.5 * (1.0 + math.cos(math.pi * vx / vxlow))
                kappa = kappa * abs(vx / vxlow)
            total = abs(vx) + abs(math.tan(alpha) * vx)
            if total < vxlow:
                alpha = alpha * (total / vxlow)
        load = self.fz_unlimited
        load_low = load
        if clamp:
            alpha = min(max(alpha, ty.ALPMIN), ty.ALPMAX)
            gamma = min(max(gamma, ty.CAMMIN), ty.CAMMAX)
            load = min(load, ty.FZMAX)
            load_low = max(load, ty.FZMIN)
            p = min(max(p, ty.PRESMIN), ty.PRESMAX)
            kappa = min(max(kappa, ty.KPUMIN), ty.KPUMAX)
        self.fz, self.fz_low = load, load_low
        self.kappa, self.alpha, self.gamma, self.p = kappa, alpha, gamma, p

        self.fz0 = ty.LFZO * ty.FNOMIN
        self.dfz = (load - self.fz0) / self.fz0
        self.dpi = (p - ty.NOMPRES) / ty.NOMPRES if ty.NOMPRES > 0 else 0.0
        self.a = math.tan(alpha) * sign(vx)  # alpha*
        self.g = math.sin(gamma)              # gamma*
        slide_x = -kappa * abs(vx)
        slide_y = math.tan(alpha) * abs(vx)
        v_contact = math.hypot(vx, slide_y)
        self.cos_alpha_prime = vx / (v_contact + EPS)
        decay = 1.0
        if ty.LMUV != 0 and ty.LONGVL > 0:
            decay = 1.0 + ty.LMUV * math.hypot(slide_x, slide_y) / ty.LONGVL
        self.lmux = ty.LMUX / decay
        self.lmuy = ty.LMUY / decay

    def cap(self, e):
        return min(e, 1.0) if self.limit else e


def longitudinal(ty, op):
    """Pure F_x0 (4.E9-4.E18) and its pieces."""
    dfz, dpi, fz = op.dfz, op.dpi, op.fz
    camber = op.gamma * (ty.LGAX if ty.mf52 else 1.0)
    mu = (ty.PDX1 + ty.PDX2 * dfz) * (1 + ty.PPX3 * dpi + ty.PPX4 * dpi ** 2) * (1 - ty.PDX3 * camber ** 2) * op.lmux
    if fz == 0:
        mu = 0.0
    d = mu * fz
    c = ty.PCX1 * ty.LCX
    stiffness = fz * (ty.PKX1 + ty.PKX2 * dfz) * math.exp(ty.PKX3 * dfz) * (1 + ty.PPX1 * dpi + ty.PPX2 * dpi ** 2) * ty.LKX
    b = stiffness / (c * d + EPS * sign_pos(d))
    sh = (ty.PHX1 + ty.PHX2 * dfz) * ty.LHX
    sv = fz * (ty.PVX1 + ty.PVX2 * dfz) * ty.LVX * op.lmux
    if op.low:
        sh, sv = sh * op.smooth, sv * op.smooth
    x = op.kappa + sh
    e = op.cap((ty.PEX1 + ty.PEX2 * dfz + ty.PEX3 * dfz ** 2) * (1 - ty.PEX4 * sign(x)) * ty.LEX)
    f = magic(b, c, d, e, x) + sv
    if op.vx < 0:
        f = -f
    return {"f": f, "mu": mu, "K": stiffness}


def lateral(ty, op, gamma_star):
    """Pure F_y0 (4.E19-4.E30) at the camber term gamma_star."""
    dfz, dpi, fz, fz0 = op.dfz, op.dpi, op.fz, op.fz0
    g = gamma_star * (ty.LGAY if ty.mf52 else 1.0)
    k = (ty.PKY1 * fz0 * (1 + ty.PPY1 * dpi) * (1 - ty.PKY3 * abs(g))
         * math.sin(ty.PKY4 * math.atan((fz / fz0) / ((ty.PKY2 + ty.PKY5 * g ** 2) * (1 + ty.PPY2 * dpi)))) * ty.LKY)
    sv_camber = fz * (ty.PVY3 + ty.PVY4 * dfz) * g * ty.LKYC * op.lmuy
    if ty.mf52:
        sh = (ty.PHY1 + ty.PHY2 * dfz) * ty.LHY + ty.PHY3 * g * ty.LKYC
    else:
        k_camber = fz * (ty.PKY6 + ty.PKY7 * dfz) * (1 + ty.PPY5 * dpi) * ty.LKYC
        sh = (ty.PHY1 + ty.PHY2 * dfz) * ty.LHY + (k_camber * g - sv_camber) / (k + EPS * sign_pos(k))
    sv = fz * (ty.PVY1 + ty.PVY2 * dfz) * ty.LVY * op.lmuy + sv_camber
    if op.low:
        sh, sv = sh * op.smooth, sv * op.smooth
    x = op.a + sh
    mu = (ty.PDY1 + ty.PDY2 * dfz) * (1 + ty.PPY3 * dpi + ty.PPY4 * dpi ** 2) * (1 - ty.PDY3 * g ** 2) * op.lmuy
    d = mu * fz
    c = ty.PCY1 * ty.LCY
    e = op.cap((ty.PEY1 + ty.PEY2 * dfz) * (1 + ty.PEY5 * g ** 2 - (ty.PEY3 + ty.PEY4 * g) * sign_pos(x)) * ty.LEY)
    b = k / (c * d + EPS * sign_pos(d))
    f = magic(b, c, d, e, x) + sv
    if op.vx < 0:
        f = -f
    if fz == 0:
        mu = 0.0
    return {"f": f, "mu": mu, "K": k, "sh": sh, "sv": sv, "B": b, "C": c, "g": g}


def kappa_induced(ty, op, g, mu):
    """S_Vyk (4.E66, 4.E67), with the low-speed factor."""
    dv = mu * op.fz * (ty.RVY1 + ty.RVY2 * op.dfz + ty.RVY3 * g) * math.cos(math.atan(ty.RVY4 * op.a))
    s = dv * math.sin(ty.RVY5 * math.atan(ty.RVY6 * op.kappa)) * ty.LVYKA
    return s * op.smooth if op.low else s


def g_yk(ty, op, g):
    """G_yk (4.E59-4.E65)."""
    b = (ty.RBY1 + ty.RBY4 * g ** 2) * math.cos(math.atan(ty.RBY2 * (op.a - ty.RBY3))) * ty.LYKA
    return weight(b, ty.RCY1, op.cap(ty.REY1 + ty.REY2 * op.dfz), op.kappa, ty.RHY1 + ty.RHY2 * op.dfz)


def evaluate(ty, fz, kappa, alpha, gamma, vx, pressure, low_speed, clamp, limit):
    op = Operating(ty, fz, kappa, alpha, gamma, vx, pressure, low_speed, clamp, limit)
    r0, fnom = ty.UNLOADED_RADIUS, ty.FNOMIN
    lon = longitudinal(ty, op)
    lat = lateral(ty, op, op.g)
    lat_flat = lateral(ty, op, 0.0)

    # Combined slip.
    b_xa = (ty.RBX1 + ty.RBX3 * op.g ** 2) * math.cos(math.atan(ty.RBX2 * op.kappa)) * ty.LXAL
    fx = weight(b_xa, ty.RCX1, op.cap(ty.REX1 + ty.REX2 * op.dfz), op.a, ty.RHX1) * lon["f"]
    g = lat["g"]
    fy = g_yk(ty, op, g) * lat["f"] + kappa_induced(ty, op, g, lat["mu"])

    # Aligning moment.
    dfz, dpi = op.dfz, op.dpi
    scale_z = ty.LGAZ if ty.mf52 else 1.0
    gz, gzs = op.gamma * scale_z, op.g * scale_z
    load = (0.0 if op.fz <= 0 else op.fz_low) if op.clamp else op.fz
    k_prime = lat["K"] + EPS * sign_pos(lat["K"])
    alpha_r = op.a + lat["sh"] + lat["sv"] / k_prime
    alpha_t = op.a + ty.QHZ1 + ty.QHZ2 * dfz + (ty.QHZ3 + ty.QHZ4 * dfz) * gzs
    d_t = ((ty.QDZ1 + ty.QDZ2 * dfz) * (1 - ty.PPZ1 * dpi) * (1 + ty.QDZ3 * gz + ty.QDZ4 * gz ** 2)
           * load * (r0 / op.fz0) * ty.LTR)
    b_t = (ty.QBZ1 + ty.QBZ2 * dfz + ty.QBZ3 * dfz ** 2) * (1 + ty.QBZ4 * gz + ty.QBZ5 * abs(gz)) * ty.LKY / op.lmuy
    c_t = ty.QCZ1
    e_t = op.cap((ty.QEZ1 + ty.QEZ2 * dfz + ty.QEZ3 * dfz ** 2)
                 * (1 + (ty.QEZ4 + ty.QEZ5 * gzs) * (2 / math.pi) * math.atan(b_t * c_t * alpha_t)))
    d_r = (load * r0 * ((ty.QDZ6 + ty.QDZ7 * dfz) * ty.LRES
                        + ((ty.QDZ8 + ty.QDZ9 * dfz) * (1 + ty.PPZ2 * dpi) + (ty.QDZ10 + ty.QDZ11 * dfz) * abs(gzs))
                        * gzs * ty.LKZC)
           * op.lmuy * sign(vx) * math.cos(op.a))
    b_r = ty.QBZ9 * ty.LKY / op.lmuy + ty.QBZ10 * lat["B"] * lat["C"]
    slip_term = (lon["K"] / k_prime) ** 2 * op.kappa ** 2

    def equivalent(angle):
        return math.atan(math.sqrt(math.tan(angle) ** 2 + slip_term)) * sign(angle)

    at_eq = equivalent(alpha_t)
    bt_eq = b_t * at_eq
    trail = d_t * math.cos(c_t * math.atan(bt_eq - e_t * (bt_eq - math.atan(bt_eq)))) * op.cos_alpha_prime * ty.LFZO
    residual = d_r * math.cos(math.atan(b_r * equivalent(alpha_r)))
    if op.low:
        trail, residual = trail * op.smooth, residual * op.smooth
    arm = r0 * (ty.SSZ1 + ty.SSZ2 * (fy / fnom) + (ty.SSZ3 + ty.SSZ4 * dfz) * gz) * ty.LS
    if ty.mf52:
        mz = -trail * (fy - kappa_induced(ty, op, g, lat_flat["mu"])) + residual + arm * fx
    else:
        mz = -trail * g_yk(ty, op, g) * lat_flat["f"] + residual + arm * fx

    # Overturning moment.
    fz_x = op.fz
    if ty.FZMIN > 0 and fz_x < ty.FZMIN:
        fz_x = fz_x * (fz_x / ty.FZMIN) ** 2
    gm = op.gamma
    mx = (r0 * fz_x * ty.LMX * (ty.QSX1 * ty.LVMX - ty.QSX2 * gm * (1 + ty.PPMX1 * dpi) - ty.QSX12 * gm * abs(gm)
                                + ty.QSX3 * fy / fnom
                                + ty.QSX4 * math.cos(ty.QSX5 * math.atan((ty.QSX6 * fz_x / fnom) ** 2))
                                * math.sin(ty.QSX7 * gm + ty.QSX8 * math.atan(ty.QSX9 * fy / fnom))
                                + ty.QSX10 * math.atan(ty.QSX11 * fz_x / fnom) * gm)
          + r0 * fy * ty.LMX * (ty.QSX13 + ty.QSX14 * abs(gm)))

    # Rolling resistance moment.
    my = 0.0
    if vx != 0:
        fz_y = op.fz_unlimited
        if ty.FZMIN > 0 and fz_y < ty.FZMIN:
            fz_y = fz_y * (fz_y / ty.FZMIN)
        v = vx / ty.LONGVL if ty.LONGVL > 0 else 0.0
        if ty.mf52:
            my = -r0 * fz_y * ty.LMY * (ty.QSY1 + ty.QSY2 * fx / fnom + ty.QSY3 * abs(v) + ty.QSY4 * v ** 4)
        else:
            pressure_factor = (op.p / ty.NOMPRES) ** ty.QSY8 if ty.NOMPRES > 0 else 1.0
            my = (-r0 * fnom * ty.LMY
                  * (ty.QSY1 + ty.QSY2 * fx / fnom + ty.QSY3 * abs(v) + ty.QSY4 * v ** 4
                     + (ty.QSY5 + ty.QSY6 * fz_y / fnom) * gm ** 2)
                  * (fz_y / fnom) ** ty.QSY7 * pressure_factor)
        if vx < 0:
            my = -my
        if low_speed and ty.VXLOW > 0:
            high = ty.VXLOW / abs(vx) - 1.0
            low = -1.0 - ty.VXLOW - high
            k = op.kappa_unlimited
            if low <= k <= high:
                my *= math.sin((math.pi / 2) * (k + 1.0) / (high + 1.0))
            elif k < low:
                my = -my
    return fx, fy, mz, mx, my


def main(argv):
    if len(argv) != 3:
        print(__doc__)
        return 2
    ty = Tyre(argv[1])
    names = ("fx", "fy", "mz", "mx", "my")
    worst = dict.fromkeys(names, 0.0)
    peak = dict.fromkeys(names, 0.0)
    rows = 0
    with open(argv[2], newline="") as fh:
        for row in csv.DictReader(fh):
            args = [float(row[k]) for k in ("fz", "kappa", "alpha", "gamma", "vx", "pressure")]
            flags = [row[k] == "1" for k in ("low_speed", "clamp", "limit")]
            ours = evaluate(ty, *args, *flags)
            for name, value in zip(names, ours):
                theirs = float(row[name])
                worst[name] = max(worst[name], abs(theirs - value))
                peak[name] = max(peak[name], abs(theirs))
            rows += 1
    if rows == 0:
        print("mf61_reference.py: no rows in", argv[2])
        return 2
    rel = {n: worst[n] / peak[n] if peak[n] > 0 else worst[n] for n in names}
    print("max_rel " + " ".join("%s=%.3e" % (n, rel[n]) for n in names) + " rows=%d" % rows)
    ok = rel["fx"] <= 1e-6 and rel["fy"] <= 1e-6 and rel["mz"] <= 1e-4
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv))
