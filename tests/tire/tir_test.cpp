// The .tir reader (tire/tir.hpp): the real MF 6.1 file, layouts, defaults, versions,
// line ends, number forms, case, units, and the FILE:LINE:COL messages of bad input.
#include "tractionlab/tire/tir.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace {

using tl::tire::MfVersion;
using tl::tire::parse_tir;
using tl::tire::read_tir;
using tl::tire::TirError;
using tl::tire::TirFile;

const std::string kRealFile = std::string(TL_SOURCE_DIR) + "/tests/tire/data/MagicFormula61_Parameters.tir";

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// The message of the TirError that parsing `text` throws ("" if it parses).
std::string error_of(const std::string& text, const std::string& name = "t.tir") {
  try {
    parse_tir(text, name);
  } catch (const TirError& e) {
    return e.what();
  }
  return "";
}

// The smallest file the reader accepts, plus `more` lines.
std::string minimal(const std::string& more = "", const std::string& fittyp = "61") {
  return "[MODEL]\nFITTYP = " + fittyp + "\n[DIMENSION]\nUNLOADED_RADIUS = 0.3\n[VERTICAL]\nFNOMIN = 4000\n" + more;
}

bool listed(const std::vector<std::string>& v, const std::string& s) {
  for (const auto& x : v)
    if (x == s) return true;
  return false;
}

// Every coefficient of two parses is the same double.
void expect_same_coefficients(const TirFile& a, const TirFile& b) {
#define TL_TEST_SAME(name, dim, use, def) EXPECT_EQ(a.p.name, b.p.name) << #name;
  TL_TIRE_TIR_KEYS(TL_TEST_SAME)
#undef TL_TEST_SAME
  EXPECT_EQ(a.fittyp, b.fittyp);
  EXPECT_EQ(a.version, b.version);
  EXPECT_EQ(a.defaulted, b.defaulted);
}

TEST(TirReader, RealFileParsesWithTheValuesReadByEye) {
  const TirFile t = read_tir(kRealFile);
  EXPECT_EQ(t.fittyp, 61);
  EXPECT_EQ(t.version, MfVersion::MF61);
  EXPECT_EQ(t.property_file_format, "USER");
  EXPECT_EQ(t.strings.at("TYRESIDE"), "RIGHT");
  EXPECT_EQ(t.strings.at("FILE_TYPE"), "tir");
  EXPECT_EQ(t.units.length, "meter");
  EXPECT_EQ(t.units.angle, "radians");
  // Values read off the file by eye.
  EXPECT_EQ(t.p.FNOMIN, 6752.0);
  EXPECT_EQ(t.p.UNLOADED_RADIUS, 0.3943);
  EXPECT_EQ(t.p.LONGVL, 16.6);
  EXPECT_EQ(t.p.VXLOW, 1.0);
  EXPECT_EQ(t.p.NOMPRES, 260000.0);
  EXPECT_EQ(t.p.INFLPRES, 260000.0);
  EXPECT_EQ(t.p.VERTICAL_STIFFNESS, 314931.2969);
  EXPECT_EQ(t.p.MASS, 17.451);  // [INERTIA] MASS, not [UNITS] MASS = 'kg'
  EXPECT_EQ(t.p.FZMAX, 18000.0);
  EXPECT_EQ(t.p.ALPMIN, -0.96);
  EXPECT_EQ(t.p.CAMMIN, -0.0873);
  EXPECT_EQ(t.p.PCX1, 1.5482);
  EXPECT_EQ(t.p.PHX1, -0.0017527);
  EXPECT_EQ(t.p.RBX3, 607.8133);
  EXPECT_EQ(t.p.PKY1, -28.3155);
  EXPECT_EQ(t.p.PEY5, 57.615);
  EXPECT_EQ(t.p.RVY4, -97.0538);
  EXPECT_EQ(t.p.QSX1, 0.00062469);
  EXPECT_EQ(t.p.QSY4, 4e-05);
  EXPECT_EQ(t.p.QBZ10, 17.3439);
  EXPECT_EQ(t.p.QDZ11, -4.3212);
  EXPECT_EQ(t.p.PHYP4, -4.0);
  EXPECT_EQ(t.p.LMP, 1.0);
  // The keys it omits (tests/tire/data/README.md) that belong to MF 6.1.
  EXPECT_EQ(t.defaulted, (std::vector<std::string>{"LCZ", "LMUV"}));
  EXPECT_EQ(t.p.LMUV, 0.0);
  EXPECT_EQ(t.p.LCZ, 1.0);
  EXPECT_TRUE(t.unknown.empty());
  EXPECT_TRUE(t.has("pcx1"));
  EXPECT_FALSE(t.has("LMUV"));
  EXPECT_EQ(t.coefficient("pky1"), -28.3155);
  EXPECT_TRUE(TirFile::is_known("QSX14"));
  EXPECT_FALSE(TirFile::is_known("QBZ6"));
  EXPECT_THROW((void)t.coefficient("NOPE"), std::out_of_range);
}

TEST(TirReader, EveryKeyInOneSectionOrNoneReadsTheSame) {
  const std::string text = slurp(kRealFile);
  const TirFile sectioned = parse_tir(text, "real.tir");
  std::string flat, one = "[TYRE]\n";
  std::istringstream in(text);
  for (std::string ln; std::getline(in, ln);) {
    if (!ln.empty() && ln[0] == '[') continue;  // drop the section headers
    flat += ln + "\n";
    one += ln + "\n";
  }
  expect_same_coefficients(sectioned, parse_tir(flat, "flat.tir"));
  expect_same_coefficients(sectioned, parse_tir(one, "one.tir"));
  EXPECT_EQ(parse_tir(flat, "flat.tir").p.MASS, 17.451);
  EXPECT_EQ(parse_tir(flat, "flat.tir").units.mass, "kg");
}

TEST(TirReader, MissingCoefficientsTakeTheMfDefaultsAndAreListed) {
  const TirFile t = parse_tir(minimal("[LONGITUDINAL_COEFFICIENTS]\nPCX1 = 1.6\n"), "m.tir");
  EXPECT_EQ(t.p.PCX1, 1.6);
  EXPECT_FALSE(listed(t.defaulted, "PCX1"));
  EXPECT_FALSE(listed(t.defaulted, "FNOMIN"));
  for (const char* k : {"PDX1", "PKY1", "QSX1", "LMUX", "LFZO", "LMUV", "PPX1", "QSY8", "FZMAX", "NOMPRES", "RBY4"})
    EXPECT_TRUE(listed(t.defaulted, k)) << k;
  // MF 5.2 and MF 6.2 only keys are not listed for an MF 6.1 file.
  for (const char* k : {"PHY3", "PTX1", "LGAY", "Q_CAM1", "ROAD_INCREMENT"}) EXPECT_FALSE(listed(t.defaulted, k)) << k;
  EXPECT_EQ(t.p.PDX1, 0.0);
  EXPECT_EQ(t.p.LMUX, 1.0);  // scaling factors 1
  EXPECT_EQ(t.p.LKYC, 1.0);
  EXPECT_EQ(t.p.LMUV, 0.0);  // ... except LMUV
  EXPECT_EQ(t.p.Q_RE0, 1.0);
  EXPECT_EQ(t.p.PKY4, 0.0);
  EXPECT_EQ(t.p.FZMIN, 0.0);
  EXPECT_TRUE(std::isinf(t.p.FZMAX));  // absent limits do not clamp
  EXPECT_TRUE(std::isinf(t.p.ALPMIN) && t.p.ALPMIN < 0.0);
  EXPECT_EQ(t.p.INFLPRES, t.p.NOMPRES);
}

TEST(TirReader, EachFittyp) {
  EXPECT_EQ(parse_tir(minimal(), "a").version, MfVersion::MF61);
  EXPECT_EQ(parse_tir(minimal("", "62"), "a").version, MfVersion::MF62);
  const TirFile mf52 = parse_tir(minimal("", "6"), "a");
  EXPECT_EQ(mf52.version, MfVersion::MF52);
  EXPECT_EQ(mf52.fittyp, 6);
  EXPECT_EQ(mf52.p.PKY4, 2.0);  // the constant of the MF 5.2 K_ya
  EXPECT_TRUE(listed(mf52.defaulted, "PHY3"));
  EXPECT_TRUE(listed(mf52.defaulted, "LGAY"));
  EXPECT_FALSE(listed(mf52.defaulted, "PPX1"));  // MF 6 only
  EXPECT_FALSE(listed(mf52.defaulted, "PKY4"));
  EXPECT_EQ(parse_tir(minimal("", "21"), "a").version, MfVersion::MF52);
  EXPECT_EQ(parse_tir(minimal("[MODEL]\nPROPERTY_FILE_FORMAT = 'PAC2002'\n", "6"), "a").version, MfVersion::PAC2002);
  const TirFile pac = parse_tir(
      "[MODEL]\nPROPERTY_FILE_FORMAT = 'pac2002'\n[DIMENSION]\nUNLOADED_RADIUS = 0.3\n[VERTICAL]\nFNOMIN = 4000\n", "p");
  EXPECT_EQ(pac.version, MfVersion::PAC2002);
  EXPECT_EQ(pac.fittyp, 0);
  EXPECT_EQ(pac.p.PKY4, 2.0);
  EXPECT_EQ(error_of(minimal("", "5")),
            "t.tir:2:1: FITTYP 5 is not supported (expected FITTYP = 6 or 21 (MF 5.2), 61 (MF 6.1) or 62 (MF 6.2))");
  EXPECT_EQ(error_of(minimal("", "61.5")), "t.tir:2:10: FITTYP 61.5 is not an integer (expected FITTYP = 6, 21, 61 or 62)");
  EXPECT_EQ(error_of(minimal("PROPERTY_FILE_FORMAT = 'PAC2002'\n", "62")),
            "t.tir:2:1: FITTYP 62 with PROPERTY_FILE_FORMAT 'PAC2002' (expected FITTYP 6, 21 or none for a PAC2002 file)");
  EXPECT_EQ(error_of("[MODEL]\nLONGVL = 10\n[DIMENSION]\nUNLOADED_RADIUS = 0.3\n[VERTICAL]\nFNOMIN = 4000\n"),
            "t.tir:1:1: missing FITTYP (expected FITTYP = 6, 21, 61 or 62 in [MODEL], or PROPERTY_FILE_FORMAT = 'PAC2002')");
}

TEST(TirReader, CrlfLineEndsReadTheSame) {
  const std::string text = slurp(kRealFile);
  std::string crlf;
  for (char c : text) {
    if (c == '\n') crlf += '\r';
    crlf += c;
  }
  ASSERT_NE(crlf.size(), text.size());
  expect_same_coefficients(parse_tir(text, "lf"), parse_tir(crlf, "crlf"));
  // A byte order mark and a last line without a line end.
  expect_same_coefficients(parse_tir(minimal("PCX1 = 1.5\n"), "a"), parse_tir("\xEF\xBB\xBF" + minimal("PCX1 = 1.5"), "b"));
}

TEST(TirReader, NumberFormsAndFortranExponents) {
  const TirFile t = parse_tir(minimal("[LONGITUDINAL_COEFFICIENTS]\n"
                                      "PHX1 = -1.7527D-3\n"
                                      "PHX2 = 6.8824d-04\n"
                                      "PVX1 = +2.5E+1\n"
                                      "PVX2 = .5\n"
                                      "PDX1 = 3.\n"
                                      "PDX2 = 1D2\n"
                                      "PDX3 = -0\n"
                                      "PEX1 = 1e-300\n"),
                              "n");
  EXPECT_EQ(t.p.PHX1, -1.7527e-3);
  EXPECT_EQ(t.p.PHX2, 6.8824e-4);
  EXPECT_EQ(t.p.PVX1, 25.0);
  EXPECT_EQ(t.p.PVX2, 0.5);
  EXPECT_EQ(t.p.PDX1, 3.0);
  EXPECT_EQ(t.p.PDX2, 100.0);
  EXPECT_EQ(t.p.PDX3, 0.0);
  EXPECT_EQ(t.p.PEX1, 1e-300);
  for (const char* bad : {"1.0D", "1e", "--1", "1.2.3", "inf", "nan", "NaN", "0x10", "1,5", "1e+", ".", "+", "1.5f",
                          "1_0", "e5", "1e5.5"}) {
    const std::string msg = error_of(minimal(std::string("PCX1 = ") + bad + "\n"));
    EXPECT_NE(msg.find("t.tir:7:8: "), std::string::npos) << bad << ": " << msg;
    EXPECT_NE(msg.find("(expected "), std::string::npos) << bad << ": " << msg;
  }
  EXPECT_EQ(error_of(minimal("PCX1 = 1.2.3\n")),
            "t.tir:7:8: bad number '1.2.3' for PCX1 (expected a decimal number such as 1, -2.5, 1e-3 or 1.0D-3)");
  EXPECT_EQ(error_of(minimal("PCX1 = 1e999\n")),
            "t.tir:7:8: number 1e999 out of range for PCX1 (expected a finite number of magnitude below 1.8e308 and not "
            "below 2.2e-308 unless 0)");
  EXPECT_EQ(error_of(minimal("PCX1 = 'abc'\n")),
            "t.tir:7:8: a string 'abc' for PCX1 (expected a decimal number such as 1, -2.5, 1e-3 or 1.0D-3)");
}

TEST(TirReader, KeysAndSectionsAreCaseInsensitive) {
  const TirFile t = parse_tir("[model]\nfittyp=61\n[Dimension]\nunloaded_radius=0.3\n[VERTICAL]\nFnomin = 4000\n"
                              "[scaling_coefficients]\nlmux = 0.9\n[units]\nlength='METER'\n",
                              "c");
  EXPECT_EQ(t.p.FNOMIN, 4000.0);
  EXPECT_EQ(t.p.UNLOADED_RADIUS, 0.3);
  EXPECT_EQ(t.p.LMUX, 0.9);
  EXPECT_EQ(t.units.length_si, 1.0);
}

TEST(TirReader, CommentsQuotesSpacingAndTables) {
  const TirFile t = parse_tir(minimal("$ a comment line\n"
                                      "! another\n"
                                      "   PCX1=1.5$no space before the comment\n"
                                      "\tPDX1\t =\t 1.1 ! tab separated\n"
                                      "[MODEL]\n"
                                      "TYRESIDE = 'LE$FT!'   $ quoted $ and ! are text\n"
                                      "FUNCTION_NAME = \"TNO_mftyre\"\n"
                                      "USE_MODE = 124\n"
                                      "MY_VENDOR_KEY = 3.5\n"
                                      "[SHAPE]\n"
                                      "{radial width}\n"
                                      " 1.0    0.0\n"
                                      " -0.9   1.0\n"),
                              "q");
  EXPECT_EQ(t.p.PCX1, 1.5);
  EXPECT_EQ(t.p.PDX1, 1.1);
  EXPECT_EQ(t.strings.at("TYRESIDE"), "LE$FT!");
  EXPECT_EQ(t.strings.at("FUNCTION_NAME"), "TNO_mftyre");
  EXPECT_EQ(t.p.USE_MODE, 124.0);
  EXPECT_EQ(t.unknown, (std::vector<std::string>{"MY_VENDOR_KEY"}));
  EXPECT_EQ(t.extra.at("MY_VENDOR_KEY"), 3.5);
}

TEST(TirReader, MalformedLinesGiveFileLineColumnMessages) {
  struct Case {
    std::string more, message;
  };
  const std::vector<Case> cases = {
      {"PCX1 1.5\n", "t.tir:7:6: unexpected '1' after key PCX1 (expected KEY = VALUE)"},
      {"PCX1\n", "t.tir:7:5: missing '=' after PCX1 (expected KEY = VALUE)"},
      {"PCX1 =\n", "t.tir:7:7: missing value for PCX1 (expected a number or a quoted string after '=')"},
      {"PCX1 = $ nothing\n", "t.tir:7:8: missing value for PCX1 (expected a number or a quoted string after '=')"},
      {"PCX1 = 1.5 2.5\n",
       "t.tir:7:12: unexpected '2' after the value of PCX1 (expected the end of the line or a comment starting with $ or !)"},
      {"TYRESIDE = 'LEFT\n", "t.tir:7:12: unterminated string for TYRESIDE (expected a closing ')"},
      {"TYRESIDE = LE'FT'\n", "t.tir:7:14: unexpected quote in the value of TYRESIDE (expected a number or a whole quoted string)"},
      {"[VERTICAL\n", "t.tir:7:10: unterminated section header (expected ']' closing the section name)"},
      {"[VERT-ICAL]\n", "t.tir:7:6: unexpected '-' in section name (expected ']' closing the section name)"},
      {"[]\n", "t.tir:7:2: empty or malformed section name (expected a name such as [VERTICAL])"},
      {"[VERTICAL] x\n",
       "t.tir:7:12: unexpected 'x' after the section header (expected the end of the line or a comment starting with $ or !)"},
      {"FNOMIN = 5000\n", "t.tir:7:1: duplicate key FNOMIN (first given at line 6) (expected each key once)"},
      {" 1.0 2.0\n", "t.tir:7:2: unexpected '1' (a table row) in [VERTICAL] (expected KEY = VALUE, a [SECTION] header or a comment)"},
      {"= 3\n", "t.tir:7:1: unexpected '=' (expected KEY = VALUE, a [SECTION] header or a comment)"},
      {"P\xC3\xA9X1 = 3\n", "t.tir:7:2: unexpected '\\xc3' after key P (expected KEY = VALUE)"},
      {std::string("PCX1 = 1\x01\n"), "t.tir:7:9: control character \\x01 in the value of PCX1 (expected printable text)"},
      {std::string("TYRESIDE = 'A\0B'\n", 17), "t.tir:7:14: control character \\x00 in the value of TYRESIDE (expected printable text)"},
      {"[UNITS]\nLENGTH = 'furlong'\n",
       "t.tir:8:10: unknown LENGTH unit 'furlong' (expected one of 'meter', 'millimeter', 'centimeter', 'kilometer', "
       "'inch', 'foot', 'mile')"},
      {"[UNITS]\nPRESSURE = 'torr'\n",
       "t.tir:8:12: unknown PRESSURE unit 'torr' (expected one of 'pascal', 'kilopascal', 'megapascal', 'bar', 'mbar', "
       "'psi', 'atm')"},
      {"[UNITS]\nFORCE = 'newton'\nFORCE = 'kN'\n",
       "t.tir:9:9: duplicate unit FORCE (first given at line 8) (expected each unit once)"},
      {"FZMIN = 100\nFZMAX = 50\n", "t.tir:8:1: FZMIN > FZMAX (expected FZMIN <= FZMAX)"},
      {"LFZO = 0\n", "t.tir:7:1: LFZO must be positive (expected LFZO > 0)"},
  };
  for (const Case& c : cases) EXPECT_EQ(error_of(minimal(c.more)), c.message) << c.more;
  EXPECT_EQ(error_of("[MODEL]\nFITTYP = 61\n[VERTICAL]\nFNOMIN = 4000\n"),
            "t.tir:1:1: missing UNLOADED_RADIUS (expected UNLOADED_RADIUS = <free radius> in [DIMENSION])");
  EXPECT_EQ(error_of("[MODEL]\nFITTYP = 61\n[DIMENSION]\nUNLOADED_RADIUS = 0.3\n[VERTICAL]\nFNOMIN = -1\n"),
            "t.tir:6:1: FNOMIN must be positive (expected FNOMIN > 0)");
  EXPECT_EQ(error_of("[MODEL]\nFITTYP = 61\n[DIMENSION]\nUNLOADED_RADIUS = 0.3\n[VERTICAL]\nVERTICAL_STIFFNESS = 1\n"),
            "t.tir:5:1: missing FNOMIN (expected FNOMIN = <nominal load> in [VERTICAL])");
  // The message names the file it was given.
  EXPECT_EQ(error_of(minimal("PCX1 = x\n"), "/some/dir/front.tir").rfind("/some/dir/front.tir:7:8: ", 0), 0u);
  const std::string missing = std::string(TL_SOURCE_DIR) + "/tests/tire/data/no-such-file.tir";
  try {
    read_tir(missing);
    ADD_FAILURE() << "no error";
  } catch (const TirError& e) {
    EXPECT_EQ(std::string(e.what()), missing + ":1:1: cannot open the file (expected a readable .tir file)");
    EXPECT_EQ(e.line(), 1);
    EXPECT_EQ(e.file(), missing);
  }
}

TEST(TirReader, SizesAreBounded) {
  EXPECT_EQ(error_of(minimal("PCX1 = 1" + std::string(5000, '0') + "\n")),
            "t.tir:7:4097: line too long (5008 bytes) (expected at most 4096 bytes a line)");
  EXPECT_EQ(error_of(minimal(std::string(70, 'K') + " = 1\n")),
            "t.tir:7:1: key too long (70 bytes) (expected a key of at most 64 bytes)");
  EXPECT_EQ(error_of(minimal("TYRESIDE = '" + std::string(300, 'x') + "'\n")),
            "t.tir:7:12: value too long (300 bytes) (expected a value of at most 256 bytes)");
  std::string big = minimal();
  while (big.size() <= (4u << 20)) big += "$ padding padding padding padding padding padding padding padding\n";
  EXPECT_EQ(error_of(big).rfind("t.tir:1:1: file too large", 0), 0u);
  std::string many = minimal();
  for (int i = 0; i < 10001; ++i) many += "K" + std::to_string(i) + " = 1\n";
  EXPECT_EQ(error_of(many), "t.tir:10004:1: too many entries (expected at most 10000 KEY = VALUE lines)");
}

TEST(TirReader, NonSiUnitsAreConverted) {
  // The real file in mm, kN, deg, bar and ms (speeds in mm/ms = m/s).
  const TirFile si = read_tir(kRealFile);
  const TirFile t = parse_tir("[UNITS]\nLENGTH = 'mm'\nFORCE = 'kN'\nANGLE = 'deg'\nMASS = 'gram'\nTIME = 'ms'\n"
                              "PRESSURE = 'bar'\n"
                              "[MODEL]\nFITTYP = 61\nLONGVL = 16.6\n"
                              "[DIMENSION]\nUNLOADED_RADIUS = 394.3\n"
                              "[OPERATING_CONDITIONS]\nNOMPRES = 2.6\n"
                              "[INERTIA]\nMASS = 17451\nIXX = 400000000\n"
                              "[VERTICAL]\nFNOMIN = 6.752\nVERTICAL_STIFFNESS = 0.3149312969\nVERTICAL_DAMPING = 0.5\n"
                              "Q_CAM2 = 0.004\nQ_FYS1 = 0.1\n"
                              "[STRUCTURAL]\nYAW_STIFFNESS = 87.26646259971648\nFREQ_LONG = 0.08\n"
                              "[SLIP_ANGLE_RANGE]\nALPMIN = -10\nALPMAX = 10\n"
                              "[LATERAL_COEFFICIENTS]\nPKY1 = -28.3155\n",
                              "mm.tir");
  const double eps = 1e-12;
  EXPECT_NEAR(t.p.UNLOADED_RADIUS, 0.3943, eps);
  EXPECT_NEAR(t.p.FNOMIN, 6752.0, 1e-9);
  EXPECT_NEAR(t.p.VERTICAL_STIFFNESS, si.p.VERTICAL_STIFFNESS, 1e-6);  // kN/mm
  EXPECT_NEAR(t.p.VERTICAL_DAMPING, 500.0, 1e-9);                      // kN ms / mm
  EXPECT_NEAR(t.p.LONGVL, 16.6, eps);                                  // mm/ms
  EXPECT_NEAR(t.p.NOMPRES, 260000.0, 1e-6);
  EXPECT_NEAR(t.p.INFLPRES, 260000.0, 1e-6);
  EXPECT_NEAR(t.p.MASS, 17.451, eps);
  EXPECT_NEAR(t.p.IXX, 0.4, eps);  // g mm^2
  EXPECT_NEAR(t.p.ALPMAX, 10.0 * 3.14159265358979323846 / 180.0, eps);
  EXPECT_NEAR(t.p.YAW_STIFFNESS, 5000.0, 1e-9);  // kN mm / deg
  EXPECT_NEAR(t.p.FREQ_LONG, 80.0, 1e-9);        // 1/ms
  EXPECT_NEAR(t.p.Q_CAM2, 4.0, eps);             // 1/mm
  EXPECT_NEAR(t.p.Q_FYS1, 0.1 * 1000.0 * 180.0 / 3.14159265358979323846, 1e-9);  // kN/deg
  EXPECT_EQ(t.p.PKY1, -28.3155);  // MF coefficients are dimensionless: unchanged
  EXPECT_EQ(t.units.length, "mm");
  EXPECT_EQ(t.units.force_si, 1000.0);
  // Other spellings.
  const TirFile u = parse_tir(minimal("[UNITS]\nLENGTH='inch'\nFORCE='pound_force'\nPRESSURE='psi'\n"), "in.tir");
  EXPECT_NEAR(u.p.UNLOADED_RADIUS, 0.3 * 0.0254, eps);
  EXPECT_NEAR(u.p.FNOMIN, 4000.0 * 4.4482216152605, 1e-9);
}

// Hostile input: random bytes and mutations of the real file either parse or throw
// TirError; nothing else (no crash, no other exception).
TEST(TirReader, HostileInputNeverCrashes) {
  const std::string real = slurp(kRealFile);
  std::uint64_t state = 0x9E3779B97F4A7C15ull;
  const auto next = [&] {
    state ^= state << 13;
    state ^= state >> 7;
    state ^= state << 17;
    return state;
  };
  const std::string alphabet = "=[]{}'\"$!.-+eEdD0123456789 \t\r\nABCXYZ_\x00\xff";
  int parsed = 0, refused = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    std::string s;
    if (trial % 3 == 0) {
      const std::size_t n = next() % 400;
      for (std::size_t i = 0; i < n; ++i) s += static_cast<char>(next() & 0xff);
    } else if (trial % 3 == 1) {
      const std::size_t n = next() % 600;
      for (std::size_t i = 0; i < n; ++i) s += alphabet[next() % alphabet.size()];
      s = minimal(s);
    } else {
      s = real;
      const int edits = 1 + static_cast<int>(next() % 8);
      for (int e = 0; e < edits; ++e) {
        const std::size_t pos = next() % s.size();
        switch (next() % 3) {
          case 0: s.erase(pos, 1 + next() % 20); break;
          case 1: s.insert(pos, 1, alphabet[next() % alphabet.size()]); break;
          default: s[pos] = static_cast<char>(next() & 0xff); break;
        }
        if (s.empty()) s = "x";
      }
    }
    try {
      const TirFile t = parse_tir(s, "fuzz.tir");
      ++parsed;
      EXPECT_GT(t.p.FNOMIN, 0.0);
    } catch (const TirError& e) {
      ++refused;
      EXPECT_EQ(std::string(e.what()).rfind("fuzz.tir:", 0), 0u) << e.what();
      EXPECT_NE(std::string(e.what()).find(" (expected "), std::string::npos) << e.what();
    }
  }
  EXPECT_GT(parsed, 0);
  EXPECT_GT(refused, 0);
}

}  // namespace
