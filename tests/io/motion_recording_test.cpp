// Motion files for driven attachments: CSV and OpenSim storage, and what they may not be.

#include "io/motion_recording.hpp"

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
                     const std::string& column = "") {
  try {
    read_motion(write(name, text).string(), column);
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

}  // namespace
}  // namespace myofem::io
