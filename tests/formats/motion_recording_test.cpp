// Motion files for driven attachments: CSV and OpenSim storage, and what they may not be.

#include "formats/motion_recording.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

namespace myofem::io {
namespace {

namespace fs = std::filesystem;

fs::path write(const std::string& name, const std::string& text) {
  const fs::path p = fs::temp_directory_path() / ("myofem_motion_" + name);
  std::ofstream(p) << text;
  return p;
}

// The error `read_motion` throws for `text` in a file named `name`.
std::string error_of(const std::string& name, const std::string& text,
                     const std::string& column = "", MotionKind kind = MotionKind::kAny) {
  try {
    read_motion(write(name, text).string(), column, kind);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "no error";
}

TEST(MotionRecording, ReadsACsvLength) {
  const MotionRecording m = read_motion(
      write("length.csv", "time_s,mtu_length_m\n0,0.22\n0.01,0.221\n0.02,0.223\n").string());
  EXPECT_EQ(m.column, "mtu_length_m");
  ASSERT_EQ(m.time_s.size(), 3u);
  EXPECT_DOUBLE_EQ(m.value[2], 0.223);
  EXPECT_NEAR(m.sample_interval_s(), 0.01, 1e-15);
  EXPECT_FALSE(m.in_degrees);
  EXPECT_TRUE(
      read_motion(write("deg.csv", "time_s,elbow_deg\n0,10\n0.5,20\n").string()).in_degrees);
}

TEST(MotionRecording, ReadsAnOpenSimStorageColumnByName) {
  // As OpenSim's inverse kinematics writes a .mot: tab-separated, angles in degrees.
  const std::string mot =
      "Coordinates\nversion=1\nnRows=3\nnColumns=3\ninDegrees=yes\n\nUnits are S.I. units\n"
      "endheader\ntime\tshoulder_elv\telbow_flexion\n"
      "0.00\t 5.0\t 30.0\n0.01\t 5.1\t 31.0\n0.02\t 5.2\t 32.5\n";
  const MotionRecording m = read_motion(write("ik.mot", mot).string(), "elbow_flexion");
  EXPECT_TRUE(m.in_degrees);
  EXPECT_EQ(m.column, "elbow_flexion");
  EXPECT_DOUBLE_EQ(m.value[2], 32.5);
  // Several columns and none named: refused, listing them.
  EXPECT_NE(error_of("ik2.mot", mot).find("columns are: shoulder_elv, elbow_flexion"),
            std::string::npos);
}

TEST(MotionRecording, RefusesWhatIsNotAMotionNamingTheLine) {
  EXPECT_NE(error_of("back.csv", "time_s,l\n0,1\n0.02,1\n0.01,1\n").find("back.csv:4: time 0.01"),
            std::string::npos);
  EXPECT_NE(error_of("nan.csv", "time_s,l\n0,1\n0.01,nan\n").find("nan.csv:3: 'nan'"),
            std::string::npos);
  EXPECT_NE(error_of("cells.csv", "time_s,l\n0,1\n0.01\n").find("cells.csv:3: 1 cells"),
            std::string::npos);
  EXPECT_NE(error_of("uneven.csv", "time_s,l\n0,1\n0.01,1\n0.03,1\n").find("evenly sampled"),
            std::string::npos);
  EXPECT_NE(error_of("one.csv", "time_s,l\n0,1\n").find("fewer than 2 samples"), std::string::npos);
  EXPECT_NE(error_of("col.csv", "time_s,l\n0,1\n1,2\n", "angle").find("no column 'angle'"),
            std::string::npos);
  EXPECT_NE(error_of("head.csv", "t,l\n0,1\n").find("head.csv:1: the header must start"),
            std::string::npos);
  EXPECT_NE(error_of("noend.sto", "Length\nversion=1\ntime\tbic\n0\t1\n").find("endheader"),
            std::string::npos);
}

// What the live motion topic refuses, a file may not bring either: a length that is not
// positive, a value beyond 10 m or rad, a header that its rows contradict.
TEST(MotionRecording, RefusesValuesNoBodyHasAndHeadersTheRowsContradict) {
  const std::string huge = error_of("huge.csv", "time_s,mtu_length_m\n0,0.22\n0.01,1e30\n");
  EXPECT_NE(huge.find("huge.csv:3: column 'mtu_length_m': a muscle-tendon length of 1e+30 m: "
                      "accepted (0, 10] m"),
            std::string::npos)
      << huge;
  const std::string negative =
      error_of("neg.csv", "time_s,l\n0,0.22\n0.01,-5\n", "", MotionKind::kLength);
  EXPECT_NE(negative.find("neg.csv:3: column 'l': a muscle-tendon length of -5 m"),
            std::string::npos)
      << negative;
  EXPECT_NE(error_of("zero.csv", "time_s,mtu_length_m\n0,0\n0.01,0.2\n").find("zero.csv:2:"),
            std::string::npos);
  // An angle may be negative, within 10 rad; 720 degrees is 12.6 rad.
  EXPECT_EQ(error_of("ok.csv", "time_s,elbow_rad\n0,-1.5\n0.01,-1.4\n"), "no error");
  EXPECT_NE(error_of("turns.csv", "time_s,knee_deg\n0,10\n0.01,720\n")
                .find("turns.csv:3: column "
                      "'knee_deg': 12.566"),
            std::string::npos);
  EXPECT_NE(error_of("any.csv", "time_s,x\n0,0.2\n0.01,11\n").find("any.csv:3: column 'x': 11"),
            std::string::npos);
  // An OpenSim header that says 999999 rows of 5 columns over 3 rows of 2.
  const std::string rows =
      error_of("rows.sto",
               "Length\nversion=1\nnRows=999999\nnColumns=2\nendheader\ntime\tbic\n"
               "0\t0.2\n0.01\t0.2\n0.02\t0.2\n");
  EXPECT_NE(rows.find("rows.sto:3: the header says 999999 rows, the file has 3"), std::string::npos)
      << rows;
  const std::string columns =
      error_of("cols.sto",
               "Length\nversion=1\nnRows=2\nnColumns=5\nendheader\ntime\tbic\n"
               "0\t0.2\n0.01\t0.2\n");
  EXPECT_NE(columns.find("cols.sto:4: the header says 5 columns, the labels (line 6) name 2"),
            std::string::npos)
      << columns;
  EXPECT_NE(error_of("old.mot",
                     "Length\ndatarows 7\ndatacolumns 2\nendheader\ntime\tbic\n"
                     "0\t0.2\n0.01\t0.2\n")
                .find("old.mot:2: the header says 7 rows, the file has 2"),
            std::string::npos);
  EXPECT_NE(error_of("word.sto", "Length\nnRows=many\nendheader\ntime\tbic\n0\t0.2\n0.1\t0.2\n")
                .find("word.sto:2: 'nRows=many': nRows must be a whole number"),
            std::string::npos);
}

}  // namespace
}  // namespace myofem::io
