#include "world/recording.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>

#include "core/errors.hpp"
#include "tests/browser/synthetic_recording.hpp"

namespace mloco::world {
namespace {

namespace fs = std::filesystem;

std::string tempPath(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / "mloco_recording_test";
  fs::create_directories(dir);
  return (dir / name).string();
}

std::string readBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void writeBytes(const std::string& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

// The InputError message of reading `bytes` as a recording file ("" if it reads fine).
std::string readError(const std::string& bytes, const std::string& name) {
  const std::string path = tempPath(name);
  writeBytes(path, bytes);
  try {
    readRecording(path);
  } catch (const core::InputError& e) {
    EXPECT_EQ(e.file(), path);
    return e.what();
  }
  return "";
}

TEST(Recording, RoundTripKeepsEverything) {
  const Recording r = testing::syntheticApe();
  const std::string path = tempPath("roundtrip.bin");
  writeRecording(r, path);
  const Recording back = readRecording(path);

  EXPECT_EQ(back.robot_name, "synthetic_ape");
  EXPECT_EQ(back.world_name, "test_forest");
  EXPECT_DOUBLE_EQ(back.frame_rate, 60.0);
  ASSERT_EQ(back.bodies.size(), r.bodies.size());
  EXPECT_EQ(back.bodies[3].name, "trunk");
  EXPECT_EQ(back.bodies[3].shapes[0].kind, RecordedShape::Kind::Box);
  EXPECT_NEAR(back.bodies[3].shapes[0].size.y(), 0.34, 1e-12);
  ASSERT_EQ(back.scene.branches.size(), 2u);
  EXPECT_EQ(back.scene.branches[1].name, "b2");
  ASSERT_EQ(back.scene.heightfields.size(), 1u);
  EXPECT_EQ(back.scene.heightfields[0].heights, r.scene.heightfields[0].heights);
  ASSERT_EQ(back.scene.water.size(), 1u);
  EXPECT_DOUBLE_EQ(back.scene.water[0].area.max.x(), 2.6);
  ASSERT_EQ(back.frames.size(), r.frames.size());
  ASSERT_EQ(back.marker_names, r.marker_names);
  for (std::size_t i = 0; i < r.frames.size(); i += 17) {
    EXPECT_DOUBLE_EQ(back.frames[i].time, r.frames[i].time);
    for (std::size_t b = 0; b < r.bodies.size(); ++b) {
      EXPECT_LT((back.frames[i].bodies[b].position - r.frames[i].bodies[b].position).norm(), 1e-6);
      EXPECT_LT(back.frames[i].bodies[b].orientation.angularDistance(r.frames[i].bodies[b].orientation),
                1e-5);
    }
    EXPECT_LT((back.frames[i].markers[1] - r.frames[i].markers[1]).norm(), 1e-6);
  }
  ASSERT_EQ(back.events.size(), r.events.size());
  EXPECT_EQ(back.events[1].kind, EventKind::Release);
  EXPECT_EQ(back.events[1].text, "right_hand releases b1");
  ASSERT_EQ(back.modes.size(), 3u);
  EXPECT_EQ(back.modeAt(1.0), "brachiation");
  EXPECT_EQ(back.modeAt(2.1), "falling");
  EXPECT_EQ(back.modeAt(3.9), "fallen");
  EXPECT_FALSE(fs::exists(path + ".tmp"));
}

TEST(Recording, TenSecondTwentyBodyEpisodeIsCompact) {
  testing::SyntheticApe p;
  p.duration = 10.0;
  Recording r = testing::syntheticApe(p);
  // Pad to 20 bodies by repeating poses.
  while (r.bodies.size() < 20) {
    r.bodies.push_back(r.bodies[r.bodies.size() - 14]);
    r.bodies.back().name += "_copy";
    for (auto& f : r.frames) f.bodies.push_back(f.bodies[r.bodies.size() - 15]);
  }
  const std::string bytes = encodeRecording(r);
  EXPECT_GE(r.frames.size(), 600u);
  EXPECT_LE(r.frames.size(), 602u);
  EXPECT_LT(bytes.size(), 400u * 1024u);  // 20 bodies x 28 B x 600 frames = 336 kB plus markers
}

TEST(Recording, RecorderTakesFramesAtItsRate) {
  const Recording r = testing::syntheticApe();
  // 4 s at 60 Hz from t = 0: frames at k/60 rounded up to the 1 ms step.
  ASSERT_EQ(r.frames.size(), 241u);
  EXPECT_NEAR(r.frames[60].time, 1.0, 1e-9);
  for (std::size_t i = 1; i < r.frames.size(); ++i) {
    const double dt = r.frames[i].time - r.frames[i - 1].time;
    EXPECT_GT(dt, 0.0155);
    EXPECT_LT(dt, 0.0180);
  }
  // The robot hangs before the release and lies on the ground at the end.
  EXPECT_NEAR(r.frames[0].markers[0].z(), 2.2, 1e-9);
  EXPECT_LT(r.frames.back().markers[1].z(), 1.0);
}

TEST(Recording, RecorderRejectsMismatchedFrames) {
  Recording header = testing::syntheticApe();
  header.frames.clear();
  Recorder recorder(header);
  EXPECT_THROW(recorder.addFrame(0.0, {}, {}), core::Error);
  const std::vector<Pose> poses(header.bodies.size());
  const std::vector<Eigen::Vector3d> markers(header.marker_names.size(), Eigen::Vector3d::Zero());
  recorder.addFrame(0.0, poses, markers);
  EXPECT_FALSE(recorder.due(0.01));
  EXPECT_TRUE(recorder.due(1.0 / 60.0));
  EXPECT_THROW(recorder.addFrame(0.0, poses, markers), core::Error);
}

TEST(Recording, SetModeRecordsOnlyChangesAndLogsThem) {
  Recording header;
  Recorder recorder(header);
  recorder.setMode(0.0, "biped");
  recorder.setMode(0.5, "biped");
  recorder.setMode(1.0, "quadruped");
  ASSERT_EQ(recorder.recording().modes.size(), 2u);
  ASSERT_EQ(recorder.recording().events.size(), 1u);
  EXPECT_EQ(recorder.recording().events[0].kind, EventKind::ModeChange);
  EXPECT_EQ(recorder.recording().events[0].text, "biped -> quadruped");
}

TEST(Recording, SceneFromWorldConvertsStaticGeometry) {
  WorldSpec spec;
  spec.ground.height = 0.1;
  spec.patches.push_back({"p", Rect{{0, 0}, {1, 2}}, 0.3});
  spec.walls.push_back({"w", {0, 0}, {0, 2}, 0.1, 1.5});
  spec.branches.push_back({"b", {1, 2, 3}, {0, 2, 0}, 1.0, 0.03});
  spec.water.push_back({"r", WaterSpec::Kind::Gap, Rect{{2, 0}, {3, 1}}, 2.0});
  const RecordedScene scene = sceneFromWorld(spec);
  ASSERT_EQ(scene.boxes.size(), 2u);
  EXPECT_NEAR(scene.boxes[0].center.z(), 0.2, 1e-12);
  EXPECT_NEAR(scene.boxes[0].size.z(), 0.2, 1e-12);
  EXPECT_NEAR(scene.boxes[1].yaw, M_PI / 2, 1e-12);
  EXPECT_NEAR(scene.boxes[1].size.x(), 2.1, 1e-12);  // the centre line and the two caps
  ASSERT_EQ(scene.branches.size(), 1u);
  EXPECT_NEAR(scene.branches[0].direction.y(), 1.0, 1e-12);
  EXPECT_EQ(scene.water[0].kind, WaterSpec::Kind::Gap);
}

TEST(Recording, MissingFileIsMissingFileError) {
  try {
    readRecording(tempPath("does_not_exist.bin"));
    FAIL() << "no error";
  } catch (const core::InputError& e) {
    EXPECT_EQ(e.code(), core::ExitCode::MissingFile);
  }
}

TEST(Recording, BadMagicAndVersionAreNamed) {
  const std::string good = encodeRecording(testing::syntheticApe());
  EXPECT_NE(readError("hello world, not a recording", "text.bin").find("not an mloco recording"),
            std::string::npos);
  std::string v = good;
  v[8] = 9;
  EXPECT_NE(readError(v, "version.bin").find("unsupported format version 9"), std::string::npos);
  EXPECT_NE(readError("", "empty.bin").find("truncated"), std::string::npos);
}

TEST(Recording, EveryTruncationIsAClearError) {
  const std::string good = encodeRecording(testing::syntheticApe());
  // Cut at many points across the file, including inside every section.
  for (std::size_t cut = 0; cut < good.size(); cut += std::max<std::size_t>(1, good.size() / 97)) {
    const std::string message = readError(good.substr(0, cut), "cut.bin");
    EXPECT_NE(message.find("truncated"), std::string::npos) << "cut at " << cut << ": " << message;
  }
  const std::string message = readError(good.substr(0, good.size() - 1), "cut_last.bin");
  EXPECT_NE(message.find("section MODE (modes)"), std::string::npos) << message;
}

TEST(Recording, FlippedBytesAreChecksumErrorsNamingTheSection) {
  const std::string good = encodeRecording(testing::syntheticApe());
  // A byte in the middle of the file lies inside the frame data.
  std::string bad = good;
  bad[good.size() / 2] = static_cast<char>(bad[good.size() / 2] ^ 0x40);
  const std::string message = readError(bad, "flipped.bin");
  EXPECT_NE(message.find("section FRAM (frames)"), std::string::npos) << message;
  EXPECT_NE(message.find("checksum mismatch"), std::string::npos) << message;
  EXPECT_NE(readError(good + "x", "trailing.bin").find("unexpected bytes after the last section"),
            std::string::npos);
}

TEST(Recording, InconsistentRecordingIsRejectedBeforeWriting) {
  Recording r = testing::syntheticApe();
  const std::string path = tempPath("never_written.bin");
  fs::remove(path);
  r.frames[5].bodies.pop_back();
  try {
    writeRecording(r, path);
    FAIL() << "no error";
  } catch (const core::InputError& e) {
    EXPECT_EQ(e.file(), path);
    EXPECT_EQ(e.field(), "frames[5].bodies");
  }
  EXPECT_FALSE(fs::exists(path));
  EXPECT_FALSE(fs::exists(path + ".tmp"));

  Recording q = testing::syntheticApe();
  q.frames[3].time = q.frames[2].time;
  EXPECT_THROW(encodeRecording(q), core::InputError);
  Recording n = testing::syntheticApe();
  n.frames[1].bodies[0].orientation.coeffs() *= 2.0;
  EXPECT_THROW(encodeRecording(n), core::InputError);
  Recording nan = testing::syntheticApe();
  nan.frames[1].markers[0].x() = std::nan("");
  EXPECT_THROW(encodeRecording(nan), core::InputError);
}

TEST(Recording, FailedWriteLeavesTheOldFile) {
  const std::string path = tempPath("keep.bin");
  writeBytes(path, "old");
  Recording r = testing::syntheticApe();
  r.frame_rate = -1.0;
  EXPECT_THROW(writeRecording(r, path), core::InputError);
  EXPECT_EQ(readBytes(path), "old");
  EXPECT_THROW(writeFileAtomically("/nonexistent_dir_for_mloco/x.bin", "data"), core::InputError);
}

TEST(Recording, NamesMustBeUtf8AndValuesSane) {
  Recording r = testing::syntheticApe();
  r.robot_name = "ape\xff";
  try {
    encodeRecording(r);
    FAIL() << "accepted invalid UTF-8";
  } catch (const core::InputError& e) {
    EXPECT_EQ(e.field(), "header.robot_name");
    EXPECT_NE(e.reason().find("not valid UTF-8"), std::string::npos) << e.what();
  }
  Recording m = testing::syntheticApe();
  m.marker_names[0] = "\xc0\x80";  // an overlong encoding of NUL
  EXPECT_THROW(encodeRecording(m), core::InputError);
  Recording ok = testing::syntheticApe();
  ok.robot_name = "caf\xc3\xa9 \xe2\x82\xac \xf0\x9f\x90\x92";  // 2-, 3- and 4-byte sequences
  EXPECT_EQ(decodeRecording(encodeRecording(ok), "ok").robot_name, ok.robot_name);
  Recording far = testing::syntheticApe();
  far.frames[1].markers[0].x() = 1e30;
  EXPECT_THROW(encodeRecording(far), core::InputError);
  Recording huge = testing::syntheticApe();
  huge.scene.branches.push_back(
      RecordedBranch{"b", Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitY(), 1e300, 0.02});
  EXPECT_THROW(encodeRecording(huge), core::InputError);
}

TEST(Recording, CorpusFilesAreRefusedBeforeAllocating) {
  const std::string bad = std::string(MLOCO_SOURCE_DIR) + "/tests/data/bad/";
  for (const char* name :
       {"recording_invalid_utf8_name.bin", "recording_frame_count_huge.bin", "recording_body_count_huge.bin"})
    EXPECT_THROW(readRecording(bad + name), core::InputError) << name;
  EXPECT_NO_THROW(readRecording(std::string(MLOCO_SOURCE_DIR) + "/tests/data/small_recording.bin"));
  try {
    readRecording("/dev/zero");
    FAIL() << "read /dev/zero";
  } catch (const core::InputError& e) {
    EXPECT_EQ(e.code(), core::ExitCode::MissingFile);
  }
}

}  // namespace
}  // namespace mloco::world
