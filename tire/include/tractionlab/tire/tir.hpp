// Reader of tyre property files (.tir), the TNO / ADAMS layout that MF-Tyre, MFeval,
// Chrono, CarMaker and Simscape read: Magic Formula 6.1 and 6.2 (FITTYP 61, 62),
// MF 5.2 (FITTYP 6 or 21) and MSC's PAC2002 (PROPERTY_FILE_FORMAT = 'PAC2002').
// No evaluation here (mf61.hpp); the result is a plain struct of SI coefficients.
//
// Layout accepted:
//  - sections [MDI_HEADER], [UNITS], [MODEL], [DIMENSION], [OPERATING_CONDITIONS],
//    [INERTIA], [VERTICAL], [STRUCTURAL], [CONTACT_PATCH], [INFLATION_PRESSURE_RANGE],
//    [VERTICAL_FORCE_RANGE], [LONG_SLIP_RANGE], [SLIP_ANGLE_RANGE],
//    [INCLINATION_ANGLE_RANGE], [SCALING_COEFFICIENTS], [LONGITUDINAL_COEFFICIENTS],
//    [OVERTURNING_COEFFICIENTS], [LATERAL_COEFFICIENTS], [ROLLING_COEFFICIENTS],
//    [ALIGNING_COEFFICIENTS], [TURNSLIP_COEFFICIENTS]; keys are looked up by name, so
//    a key may stand in any section, and a file with every key in one section (or
//    before any section header) reads the same. Other sections ([SHAPE], vendor
//    ones) may hold tables ({...} headers and rows of numbers), which are skipped;
//    their KEY = VALUE lines are read like any other.
//  - KEY = VALUE with any spacing; keys and section names case-insensitive; `$` and
//    `!` start a comment (outside quotes); 'single' or "double" quoted strings;
//    numbers such as 1, -2.5, .5, 3., 1e-3 and the Fortran 1.0D-3 (d/D exponent);
//    LF or CRLF line ends; a UTF-8 byte order mark.
//  - Units ([UNITS]: LENGTH, FORCE, ANGLE, MASS, TIME, PRESSURE): the dimensional
//    keys are converted to SI (table of each key's dimension in docs/tire-mf61.md).
//    The Magic Formula coefficients themselves (P*, Q*, R*, S*, the scaling factors,
//    BREFF/DREFF/FREFF, Q_V1, PFZ1, ...) are dimensionless by the MF's own
//    normalisation (loads by FNOMIN, lengths by UNLOADED_RADIUS, pressure by NOMPRES,
//    speed by LONGVL) and defined with angles in radians, so no unit changes them:
//    they are read as they stand. An unknown unit name is refused.
//
// What a file omits: every known coefficient takes its MF default (scaling factors
// 1, LMUV 0, others 0; the exceptions, each documented at its key below: Q_RE0 = 1,
// PKY4 = 2 for MF 5.2 / PAC2002, INFLPRES = NOMPRES, absent range limits unbounded)
// and its name is listed in TirFile::defaulted (only keys that belong to the file's
// version are listed). FNOMIN and UNLOADED_RADIUS are required, and FITTYP (or
// PROPERTY_FILE_FORMAT = 'PAC2002').
//
// Errors: a malformed or unsupported file throws TirError, whose what() is
//   FILE:LINE:COL: what (expected ...)
// (LINE and COL 1-based, COL in bytes). The reader never crashes on hostile input:
// sizes are bounded (file 4 MiB, line 4096 bytes, key 64, value 256, 10000 entries),
// numbers are checked character by character and converted with std::from_chars
// (no inf, nan, hex or locale), out-of-range numbers are refused.
#pragma once

#include <limits>
#include <map>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace tl::tire {

/// A malformed, unreadable or unsupported .tir file. what() = "FILE:LINE:COL: what (expected ...)".
class TirError : public std::runtime_error {
 public:
  TirError(std::string file, int line, int column, const std::string& what, const std::string& expected);
  const std::string& file() const { return file_; }
  int line() const { return line_; }
  int column() const { return column_; }

 private:
  std::string file_;
  int line_;
  int column_;
};

/// Which equations evaluate() uses (chosen from FITTYP and PROPERTY_FILE_FORMAT).
enum class MfVersion {
  MF52,     ///< FITTYP 6 or 21: MF-Tyre 5.2
  PAC2002,  ///< PROPERTY_FILE_FORMAT 'PAC2002' (FITTYP 6, 21 or absent): evaluated as MF 5.2
  MF61,     ///< FITTYP 61
  MF62,     ///< FITTYP 62: the MF 6.1 force and moment equations, the MF 6.2 loaded radius
};

/// The units a file declares and their factors to SI (value_SI = value_file * factor).
struct TirUnits {
  std::string length = "meter", force = "newton", angle = "radian", mass = "kg", time = "second",
              pressure = "pascal";
  double length_si = 1.0, force_si = 1.0, angle_si = 1.0, mass_si = 1.0, time_si = 1.0, pressure_si = 1.0;
};

/// Every coefficient the reader knows: X(NAME, dimension, versions, default).
/// Dimensions: One (dimensionless; MF coefficients), Len, Frc (force), Mas, Tim,
/// Prs (pressure), Ang, Spd (L/T), Stf (F/L), Dmp (F T/L), Ine (M L^2), Acc (L/T^2),
/// Tor (F L / angle), Frq (1/T), PLn (1/L), FpA (F / angle).
/// Versions (which files the key belongs to, for TirFile::defaulted): All, M5 (5.2,
/// PAC2002), M6 (6.1, 6.2), M62 (6.2), Inf (bookkeeping keys, never listed).
#define TL_TIRE_TIR_KEYS(X)                                                                                       \
  /* [MODEL] */                                                                                                   \
  X(LONGVL, Spd, All, 0.0)              /* nominal (reference) speed V0, m/s; 0: the speed terms are dropped */   \
  X(VXLOW, Spd, All, 0.0)               /* speed below which the low-speed model acts, m/s; 0: never */          \
  X(ROAD_INCREMENT, Len, Inf, 0.0)                                                                                \
  X(ROAD_DIRECTION, One, Inf, 0.0)                                                                                \
  X(USER_SUB_ID, One, Inf, 0.0)                                                                                   \
  X(N_TIRE_STATES, One, Inf, 0.0)                                                                                 \
  X(USE_MODE, One, Inf, 0.0)                                                                                      \
  X(HMAX_LOCAL, Tim, Inf, 0.0)                                                                                    \
  X(TIME_SWITCH_INTEG, Tim, Inf, 0.0)                                                                             \
  /* [DIMENSION] */                                                                                               \
  X(UNLOADED_RADIUS, Len, All, 0.0) /* R0, m (required) */                                                        \
  X(WIDTH, Len, All, 0.0)                                                                                         \
  X(ASPECT_RATIO, One, All, 0.0)                                                                                  \
  X(RIM_RADIUS, Len, All, 0.0)                                                                                    \
  X(RIM_WIDTH, Len, All, 0.0)                                                                                     \
  /* [OPERATING_CONDITIONS] */                                                                                    \
  X(INFLPRES, Prs, M6, 0.0) /* inflation pressure, Pa; absent: NOMPRES */                                         \
  X(NOMPRES, Prs, M6, 0.0)  /* nominal pressure pi0, Pa; 0: no pressure dependence (dpi = 0) */                   \
  /* [INERTIA] */                                                                                                 \
  X(MASS, Mas, M6, 0.0)                                                                                           \
  X(IXX, Ine, M6, 0.0)                                                                                            \
  X(IYY, Ine, M6, 0.0)                                                                                            \
  X(BELT_MASS, Mas, M6, 0.0)                                                                                      \
  X(BELT_IXX, Ine, M6, 0.0)                                                                                       \
  X(BELT_IYY, Ine, M6, 0.0)                                                                                       \
  X(GRAVITY, Acc, M6, 0.0)                                                                                        \
  /* [VERTICAL] */                                                                                                \
  X(FNOMIN, Frc, All, 0.0) /* Fz0, N (required) */                                                                \
  X(VERTICAL_STIFFNESS, Stf, All, 0.0)                                                                            \
  X(VERTICAL_DAMPING, Dmp, All, 0.0)                                                                              \
  X(MC_CONTOUR_A, One, M6, 0.0)                                                                                   \
  X(MC_CONTOUR_B, One, M6, 0.0)                                                                                   \
  X(BREFF, One, All, 0.0)                                                                                         \
  X(DREFF, One, All, 0.0)                                                                                         \
  X(FREFF, One, All, 0.0)                                                                                         \
  X(Q_RE0, One, All, 1.0) /* free radius / R0; absent: 1 (0 would give a zero radius) */                          \
  X(Q_V1, One, All, 0.0)                                                                                          \
  X(Q_V2, One, M6, 0.0)                                                                                           \
  X(Q_FZ2, One, M6, 0.0)                                                                                          \
  X(Q_FCX, One, M6, 0.0)                                                                                          \
  X(Q_FCY, One, M6, 0.0)                                                                                          \
  X(Q_CAM, One, M6, 0.0)                                                                                          \
  X(PFZ1, One, M6, 0.0)                                                                                           \
  X(BOTTOM_OFFST, Len, M6, 0.0)                                                                                   \
  X(BOTTOM_STIFF, Stf, M6, 0.0)                                                                                   \
  X(Q_FCY2, One, M62, 0.0)                                                                                        \
  X(Q_CAM1, One, M62, 0.0)                                                                                        \
  X(Q_CAM2, PLn, M62, 0.0) /* multiplies Rl^2 where Q_CAM1 multiplies Rl: 1/length relative to Q_CAM1 */          \
  X(Q_CAM3, One, M62, 0.0)                                                                                        \
  X(Q_FYS1, FpA, M62, 0.0)                                                                                        \
  X(Q_FYS2, FpA, M62, 0.0)                                                                                        \
  X(Q_FYS3, FpA, M62, 0.0)                                                                                        \
  /* [STRUCTURAL] */                                                                                              \
  X(LONGITUDINAL_STIFFNESS, Stf, M6, 0.0)                                                                         \
  X(LATERAL_STIFFNESS, Stf, M6, 0.0)                                                                              \
  X(YAW_STIFFNESS, Tor, M6, 0.0)                                                                                  \
  X(FREQ_LONG, Frq, M6, 0.0)                                                                                      \
  X(FREQ_LAT, Frq, M6, 0.0)                                                                                       \
  X(FREQ_YAW, Frq, M6, 0.0)                                                                                       \
  X(FREQ_WINDUP, Frq, M6, 0.0)                                                                                    \
  X(DAMP_LONG, One, M6, 0.0)                                                                                      \
  X(DAMP_LAT, One, M6, 0.0)                                                                                       \
  X(DAMP_YAW, One, M6, 0.0)                                                                                       \
  X(DAMP_WINDUP, One, M6, 0.0)                                                                                    \
  X(DAMP_RESIDUAL, Tim, M6, 0.0) /* damping / stiffness, s */                                                     \
  X(DAMP_VLOW, Tim, M6, 0.0)     /* damping / stiffness, s */                                                     \
  X(Q_BVX, One, M6, 0.0)                                                                                          \
  X(Q_BVT, One, M6, 0.0)                                                                                          \
  X(PCFX1, One, M6, 0.0)                                                                                          \
  X(PCFX2, One, M6, 0.0)                                                                                          \
  X(PCFX3, One, M6, 0.0)                                                                                          \
  X(PCFY1, One, M6, 0.0)                                                                                          \
  X(PCFY2, One, M6, 0.0)                                                                                          \
  X(PCFY3, One, M6, 0.0)                                                                                          \
  X(PCMZ1, One, M6, 0.0)                                                                                          \
  /* [CONTACT_PATCH] */                                                                                           \
  X(Q_RA1, One, M6, 0.0)                                                                                          \
  X(Q_RA2, One, M6, 0.0)                                                                                          \
  X(Q_RB1, One, M6, 0.0)                                                                                          \
  X(Q_RB2, One, M6, 0.0)                                                                                          \
  X(ELLIPS_SHIFT, One, M6, 0.0)                                                                                   \
  X(ELLIPS_LENGTH, One, M6, 0.0)                                                                                  \
  X(ELLIPS_HEIGHT, One, M6, 0.0)                                                                                  \
  X(ELLIPS_ORDER, One, M6, 0.0)                                                                                   \
  X(ELLIPS_MAX_STEP, Len, M6, 0.0)                                                                                \
  X(ELLIPS_NWIDTH, One, M6, 0.0)                                                                                  \
  X(ELLIPS_NLENGTH, One, M6, 0.0)                                                                                 \
  X(Q_A1, One, M5, 0.0)                                                                                           \
  X(Q_A2, One, M5, 0.0)                                                                                           \
  /* ranges; an absent limit does not clamp */                                                                    \
  X(PRESMIN, Prs, M6, -std::numeric_limits<double>::infinity())                                                   \
  X(PRESMAX, Prs, M6, std::numeric_limits<double>::infinity())                                                    \
  X(FZMIN, Frc, All, 0.0)                                                                                         \
  X(FZMAX, Frc, All, std::numeric_limits<double>::infinity())                                                     \
  X(KPUMIN, One, All, -std::numeric_limits<double>::infinity())                                                   \
  X(KPUMAX, One, All, std::numeric_limits<double>::infinity())                                                    \
  X(ALPMIN, Ang, All, -std::numeric_limits<double>::infinity())                                                   \
  X(ALPMAX, Ang, All, std::numeric_limits<double>::infinity())                                                    \
  X(CAMMIN, Ang, All, -std::numeric_limits<double>::infinity())                                                   \
  X(CAMMAX, Ang, All, std::numeric_limits<double>::infinity())                                                    \
  /* [SCALING_COEFFICIENTS] */                                                                                    \
  X(LFZO, One, All, 1.0)                                                                                          \
  X(LCX, One, All, 1.0)                                                                                           \
  X(LMUX, One, All, 1.0)                                                                                          \
  X(LEX, One, All, 1.0)                                                                                           \
  X(LKX, One, All, 1.0)                                                                                           \
  X(LHX, One, All, 1.0)                                                                                           \
  X(LVX, One, All, 1.0)                                                                                           \
  X(LCY, One, All, 1.0)                                                                                           \
  X(LMUY, One, All, 1.0)                                                                                          \
  X(LEY, One, All, 1.0)                                                                                           \
  X(LKY, One, All, 1.0)                                                                                           \
  X(LHY, One, All, 1.0)                                                                                           \
  X(LVY, One, All, 1.0)                                                                                           \
  X(LTR, One, All, 1.0)                                                                                           \
  X(LRES, One, All, 1.0)                                                                                          \
  X(LXAL, One, All, 1.0)                                                                                          \
  X(LYKA, One, All, 1.0)                                                                                          \
  X(LVYKA, One, All, 1.0)                                                                                         \
  X(LS, One, All, 1.0)                                                                                            \
  X(LKYC, One, M6, 1.0)                                                                                           \
  X(LKZC, One, M6, 1.0)                                                                                           \
  X(LVMX, One, All, 1.0)                                                                                          \
  X(LMX, One, All, 1.0)                                                                                           \
  X(LMY, One, All, 1.0)                                                                                           \
  X(LMP, One, M6, 1.0)                                                                                            \
  X(LCZ, One, M6, 1.0)                                                                                            \
  X(LMUV, One, M6, 0.0) /* friction decay with slip speed (book 4.E7); 0: none */                                \
  X(LGAX, One, M5, 1.0) /* MF 5.2 camber scaling of Fx */                                                         \
  X(LGAY, One, M5, 1.0) /* MF 5.2 camber scaling of Fy */                                                         \
  X(LGAZ, One, M5, 1.0) /* MF 5.2 camber scaling of Mz */                                                         \
  X(LGYR, One, M5, 1.0)                                                                                           \
  X(LSGKP, One, M5, 1.0)                                                                                          \
  X(LSGAL, One, M5, 1.0)                                                                                          \
  /* [LONGITUDINAL_COEFFICIENTS] */                                                                               \
  X(PCX1, One, All, 0.0)                                                                                          \
  X(PDX1, One, All, 0.0)                                                                                          \
  X(PDX2, One, All, 0.0)                                                                                          \
  X(PDX3, One, All, 0.0)                                                                                          \
  X(PEX1, One, All, 0.0)                                                                                          \
  X(PEX2, One, All, 0.0)                                                                                          \
  X(PEX3, One, All, 0.0)                                                                                          \
  X(PEX4, One, All, 0.0)                                                                                          \
  X(PKX1, One, All, 0.0)                                                                                          \
  X(PKX2, One, All, 0.0)                                                                                          \
  X(PKX3, One, All, 0.0)                                                                                          \
  X(PHX1, One, All, 0.0)                                                                                          \
  X(PHX2, One, All, 0.0)                                                                                          \
  X(PVX1, One, All, 0.0)                                                                                          \
  X(PVX2, One, All, 0.0)                                                                                          \
  X(PPX1, One, M6, 0.0)                                                                                           \
  X(PPX2, One, M6, 0.0)                                                                                           \
  X(PPX3, One, M6, 0.0)                                                                                           \
  X(PPX4, One, M6, 0.0)                                                                                           \
  X(RBX1, One, All, 0.0)                                                                                          \
  X(RBX2, One, All, 0.0)                                                                                          \
  X(RBX3, One, M6, 0.0)                                                                                           \
  X(RCX1, One, All, 0.0)                                                                                          \
  X(REX1, One, All, 0.0)                                                                                          \
  X(REX2, One, All, 0.0)                                                                                          \
  X(RHX1, One, All, 0.0)                                                                                          \
  X(PTX1, One, M5, 0.0)                                                                                           \
  X(PTX2, One, M5, 0.0)                                                                                           \
  X(PTX3, One, M5, 0.0)                                                                                           \
  /* [OVERTURNING_COEFFICIENTS] */                                                                                \
  X(QSX1, One, All, 0.0)                                                                                          \
  X(QSX2, One, All, 0.0)                                                                                          \
  X(QSX3, One, All, 0.0)                                                                                          \
  X(QSX4, One, M6, 0.0)                                                                                           \
  X(QSX5, One, M6, 0.0)                                                                                           \
  X(QSX6, One, M6, 0.0)                                                                                           \
  X(QSX7, One, M6, 0.0)                                                                                           \
  X(QSX8, One, M6, 0.0)                                                                                           \
  X(QSX9, One, M6, 0.0)                                                                                           \
  X(QSX10, One, M6, 0.0)                                                                                          \
  X(QSX11, One, M6, 0.0)                                                                                          \
  X(QSX12, One, M6, 0.0)                                                                                          \
  X(QSX13, One, M6, 0.0)                                                                                          \
  X(QSX14, One, M6, 0.0)                                                                                          \
  X(PPMX1, One, M6, 0.0)                                                                                          \
  /* [LATERAL_COEFFICIENTS] */                                                                                    \
  X(PCY1, One, All, 0.0)                                                                                          \
  X(PDY1, One, All, 0.0)                                                                                          \
  X(PDY2, One, All, 0.0)                                                                                          \
  X(PDY3, One, All, 0.0)                                                                                          \
  X(PEY1, One, All, 0.0)                                                                                          \
  X(PEY2, One, All, 0.0)                                                                                          \
  X(PEY3, One, All, 0.0)                                                                                          \
  X(PEY4, One, All, 0.0)                                                                                          \
  X(PEY5, One, M6, 0.0)                                                                                           \
  X(PKY1, One, All, 0.0)                                                                                          \
  X(PKY2, One, All, 0.0)                                                                                          \
  X(PKY3, One, All, 0.0)                                                                                          \
  X(PKY4, One, M6, 0.0) /* MF 5.2 / PAC2002 files: 2, the constant of their K_ya */                               \
  X(PKY5, One, M6, 0.0)                                                                                           \
  X(PKY6, One, M6, 0.0)                                                                                           \
  X(PKY7, One, M6, 0.0)                                                                                           \
  X(PHY1, One, All, 0.0)                                                                                          \
  X(PHY2, One, All, 0.0)                                                                                          \
  X(PHY3, One, M5, 0.0)                                                                                           \
  X(PVY1, One, All, 0.0)                                                                                          \
  X(PVY2, One, All, 0.0)                                                                                          \
  X(PVY3, One, All, 0.0)                                                                                          \
  X(PVY4, One, All, 0.0)                                                                                          \
  X(PPY1, One, M6, 0.0)                                                                                           \
  X(PPY2, One, M6, 0.0)                                                                                           \
  X(PPY3, One, M6, 0.0)                                                                                           \
  X(PPY4, One, M6, 0.0)                                                                                           \
  X(PPY5, One, M6, 0.0)                                                                                           \
  X(RBY1, One, All, 0.0)                                                                                          \
  X(RBY2, One, All, 0.0)                                                                                          \
  X(RBY3, One, All, 0.0)                                                                                          \
  X(RBY4, One, M6, 0.0)                                                                                           \
  X(RCY1, One, All, 0.0)                                                                                          \
  X(REY1, One, All, 0.0)                                                                                          \
  X(REY2, One, All, 0.0)                                                                                          \
  X(RHY1, One, All, 0.0)                                                                                          \
  X(RHY2, One, All, 0.0)                                                                                          \
  X(RVY1, One, All, 0.0)                                                                                          \
  X(RVY2, One, All, 0.0)                                                                                          \
  X(RVY3, One, All, 0.0)                                                                                          \
  X(RVY4, One, All, 0.0)                                                                                          \
  X(RVY5, One, All, 0.0)                                                                                          \
  X(RVY6, One, All, 0.0)                                                                                          \
  X(PTY1, One, M5, 0.0)                                                                                           \
  X(PTY2, One, M5, 0.0)                                                                                           \
  /* [ROLLING_COEFFICIENTS] */                                                                                    \
  X(QSY1, One, All, 0.0)                                                                                          \
  X(QSY2, One, All, 0.0)                                                                                          \
  X(QSY3, One, All, 0.0)                                                                                          \
  X(QSY4, One, All, 0.0)                                                                                          \
  X(QSY5, One, M6, 0.0)                                                                                           \
  X(QSY6, One, M6, 0.0)                                                                                           \
  X(QSY7, One, M6, 0.0)                                                                                           \
  X(QSY8, One, M6, 0.0)                                                                                           \
  /* [ALIGNING_COEFFICIENTS] */                                                                                   \
  X(QBZ1, One, All, 0.0)                                                                                          \
  X(QBZ2, One, All, 0.0)                                                                                          \
  X(QBZ3, One, All, 0.0)                                                                                          \
  X(QBZ4, One, All, 0.0)                                                                                          \
  X(QBZ5, One, All, 0.0)                                                                                          \
  X(QBZ9, One, All, 0.0)                                                                                          \
  X(QBZ10, One, All, 0.0)                                                                                         \
  X(QCZ1, One, All, 0.0)                                                                                          \
  X(QDZ1, One, All, 0.0)                                                                                          \
  X(QDZ2, One, All, 0.0)                                                                                          \
  X(QDZ3, One, All, 0.0)                                                                                          \
  X(QDZ4, One, All, 0.0)                                                                                          \
  X(QDZ6, One, All, 0.0)                                                                                          \
  X(QDZ7, One, All, 0.0)                                                                                          \
  X(QDZ8, One, All, 0.0)                                                                                          \
  X(QDZ9, One, All, 0.0)                                                                                          \
  X(QDZ10, One, M6, 0.0)                                                                                          \
  X(QDZ11, One, M6, 0.0)                                                                                          \
  X(QEZ1, One, All, 0.0)                                                                                          \
  X(QEZ2, One, All, 0.0)                                                                                          \
  X(QEZ3, One, All, 0.0)                                                                                          \
  X(QEZ4, One, All, 0.0)                                                                                          \
  X(QEZ5, One, All, 0.0)                                                                                          \
  X(QHZ1, One, All, 0.0)                                                                                          \
  X(QHZ2, One, All, 0.0)                                                                                          \
  X(QHZ3, One, All, 0.0)                                                                                          \
  X(QHZ4, One, All, 0.0)                                                                                          \
  X(PPZ1, One, M6, 0.0)                                                                                           \
  X(PPZ2, One, M6, 0.0)                                                                                           \
  X(SSZ1, One, All, 0.0)                                                                                          \
  X(SSZ2, One, All, 0.0)                                                                                          \
  X(SSZ3, One, All, 0.0)                                                                                          \
  X(SSZ4, One, All, 0.0)                                                                                          \
  /* [TURNSLIP_COEFFICIENTS]: read, not used (no turn slip) */                                                    \
  X(PDXP1, One, M6, 0.0)                                                                                          \
  X(PDXP2, One, M6, 0.0)                                                                                          \
  X(PDXP3, One, M6, 0.0)                                                                                          \
  X(PKYP1, One, M6, 0.0)                                                                                          \
  X(PDYP1, One, M6, 0.0)                                                                                          \
  X(PDYP2, One, M6, 0.0)                                                                                          \
  X(PDYP3, One, M6, 0.0)                                                                                          \
  X(PDYP4, One, M6, 0.0)                                                                                          \
  X(PHYP1, One, M6, 0.0)                                                                                          \
  X(PHYP2, One, M6, 0.0)                                                                                          \
  X(PHYP3, One, M6, 0.0)                                                                                          \
  X(PHYP4, One, M6, 0.0)                                                                                          \
  X(PECP1, One, M6, 0.0)                                                                                          \
  X(PECP2, One, M6, 0.0)                                                                                          \
  X(QDTP1, One, M6, 0.0)                                                                                          \
  X(QCRP1, One, M6, 0.0)                                                                                          \
  X(QCRP2, One, M6, 0.0)                                                                                          \
  X(QBRP1, One, M6, 0.0)                                                                                          \
  X(QDRP1, One, M6, 0.0)

/// Every known coefficient of a .tir file, in SI (after the [UNITS] conversion).
struct MfParams {
#define TL_TIRE_TIR_FIELD(name, dim, use, def) double name = def;
  TL_TIRE_TIR_KEYS(TL_TIRE_TIR_FIELD)
#undef TL_TIRE_TIR_FIELD
};

/// A parsed .tir file.
struct TirFile {
  std::string name;                  ///< the file name used in messages
  int fittyp = 0;                    ///< FITTYP as written (0 if absent)
  MfVersion version = MfVersion::MF61;
  std::string property_file_format;  ///< PROPERTY_FILE_FORMAT as written, upper case ("" if absent)
  TirUnits units;                    ///< the units the file declared
  MfParams p;                        ///< every known coefficient, SI
  std::vector<std::string> defaulted;  ///< known keys of this version the file omits (at their defaults), file order of the key table
  std::vector<std::string> unknown;    ///< keys the reader does not know (ignored), in file order
  std::map<std::string, std::string> strings;  ///< string-valued keys (FILE_TYPE, TYRESIDE, ...), key upper case, value as written
  std::map<std::string, double> extra;         ///< numeric values of unknown keys, as written (not converted)

  /// Value of a known coefficient by name (case-insensitive), SI; throws std::out_of_range
  /// for a name the reader does not know.
  double coefficient(std::string_view key) const;
  /// Whether `key` is one the reader knows.
  static bool is_known(std::string_view key);
  /// Whether the file gave `key` (false if it was defaulted or is unknown).
  bool has(std::string_view key) const;

  std::vector<unsigned char> present;  ///< per key of the table: 1 if the file gave it (used by has())
};

/// Parse the text of a .tir file; `name` is used in error messages (FILE of FILE:LINE:COL).
TirFile parse_tir(std::string_view text, const std::string& name);

/// Read and parse a .tir file (at most 4 MiB).
TirFile read_tir(const std::string& path);

}  // namespace tl::tire
