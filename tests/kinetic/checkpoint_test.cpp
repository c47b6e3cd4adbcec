// Checkpoints in process: an engine saved mid-run and restored into a fresh engine of the
// same configuration continues bit for bit like the uninterrupted one (same event hash,
// the same complete state bytes at the end), for every number type and for the physics
// that carries extra state (spins, TC last impacts, moving and sliding walls, rechecks),
// all-pairs mode included; and the state and the file refuse what does not fit.
#include "kinetri/kinetic/checkpoint.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "kinetic/engine_scenes.hpp"
#include "kinetri/number/types.hpp"

namespace kinetri::kinetic {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Gravity, frictional inelastic impacts with the TC model, a shaken floor and ceiling,
// sliding side walls, initial spins.
EngineConfig shaken(int n, std::uint64_t seed) {
  EngineConfig c = testing::lattice_gas(n, 1.0, 0.01, 0.03, 0.5, seed, -9.81);
  c.materials = 2;
  c.laws = {{0.5, 0.5, 0.0}, {0.6, 0.4, 0.0}, {0.6, 0.4, 0.0}, {1.0, 0.0, 0.0}};
  const double f = 5, a = 3 * 9.81 / std::pow(2 * kPi * f, 2);
  for (WallInit& w : c.walls) w.material = 1;
  c.walls[2].normal = {a, f, 0};
  c.walls[3].normal = {a, f, 0};
  c.walls[0].tangential = {a, f, 0};
  c.walls[1].tangential = {a, f, kPi};
  for (DiscInit& d : c.discs) d.w = 3 * (d.vx - d.vy);
  c.tc = 1e-4;
  return c;
}

// On the flat torus: the corner cells of the triangulation are state too.
EngineConfig periodic(EngineConfig c) {
  c.periodic_x = c.periodic_y = true;
  return c;
}

struct Case {
  const char* name;
  EngineConfig config;
  std::uint64_t first, second;  // events before and after the checkpoint
};

std::vector<Case> cases() {
  return {{"elastic gas", testing::lattice_gas(80, 1.0, 0.01, 0.04, 1.0, 7), 400, 600},
          {"shaken frictional", shaken(60, 3), 400, 600},
          {"three discs, all pairs", testing::lattice_gas(3, 1.0, 0.05, 0.1, 1.0, 11, -9.81), 50, 80},
          {"periodic gas", periodic(testing::lattice_gas(64, 1.0, 0.02, 0.04, 1.0, 5)), 400, 600}};
}

template <class T>
class Checkpoint : public ::testing::Test {
 protected:
  void SetUp() override {
    if constexpr (std::is_same_v<T, number::Mpfr>) number::set_mpfr_bits(128);
  }
};
using Types = ::testing::Types<double, long double, number::Float128, number::Mpfr>;
TYPED_TEST_SUITE(Checkpoint, Types);

TYPED_TEST(Checkpoint, ResumedRunIsBitIdentical) {
  using T = TypeParam;
  for (const Case& c : cases()) {
    SCOPED_TRACE(c.name);
    Engine<T> whole(c.config);
    whole.run(1e9, c.first + c.second);

    Engine<T> before(c.config);
    before.run(1e9, c.first);
    ASSERT_EQ(before.counts().total, c.first);
    const std::string saved = save_engine_state(before);
    Engine<T> resumed(c.config);
    restore_engine_state(resumed, saved);
    EXPECT_EQ(save_engine_state(resumed), saved);  // the round trip loses nothing
    EXPECT_EQ(resumed.event_hash(), before.event_hash());

    before.run(1e9, c.second);
    resumed.run(1e9, c.second);
    ASSERT_EQ(whole.counts().total, c.first + c.second);
    EXPECT_EQ(resumed.event_hash(), whole.event_hash());
    EXPECT_EQ(before.event_hash(), whole.event_hash());
    EXPECT_TRUE(save_engine_state(resumed) == save_engine_state(whole));
    EXPECT_TRUE(resumed.error().empty()) << resumed.error();
    for (std::uint32_t i = 0; i < resumed.size(); ++i) {
      EXPECT_EQ(resumed.position(i).x, whole.position(i).x);
      EXPECT_EQ(resumed.angular_velocity(i), whole.angular_velocity(i));
    }
    EXPECT_EQ(resumed.ledger().dissipated, whole.ledger().dissipated);
    EXPECT_EQ(resumed.ledger().wall_work, whole.ledger().wall_work);
  }
}

TYPED_TEST(Checkpoint, PhysicsStateIsExercised) {
  // The shaken case must really carry the extra state through the checkpoint.
  using T = TypeParam;
  Engine<T> e(shaken(60, 3));
  e.run(1e9, 400);
  EXPECT_GT(e.sticking_impacts() + e.sliding_impacts(), 0u);
  EXPECT_GT(e.ledger().wall_work != T(0) ? 1 : 0, 0);
  EXPECT_GT(e.counts().disc_disc, 0u);
  EXPECT_GT(e.rechecks() + e.counts().flip, 0u);
}

TYPED_TEST(Checkpoint, StateThatDoesNotFitIsRefused) {
  using T = TypeParam;
  const EngineConfig config = testing::lattice_gas(40, 1.0, 0.01, 0.04, 1.0, 5);
  Engine<T> e(config);
  e.run(1e9, 100);
  const std::string saved = save_engine_state(e);
  {
    Engine<T> other(testing::lattice_gas(41, 1.0, 0.01, 0.04, 1.0, 5));
    EXPECT_THROW(restore_engine_state(other, saved), CheckpointError);
  }
  {
    Engine<T> fresh(config);
    EXPECT_THROW(restore_engine_state(fresh, saved.substr(0, saved.size() - 3)), CheckpointError);
  }
  {
    Engine<T> fresh(config);
    EXPECT_THROW(restore_engine_state(fresh, saved + "x"), CheckpointError);
  }
  // Another number type's state.
  if constexpr (std::is_same_v<T, double>) {
    Engine<long double> ld(config);
    try {
      restore_engine_state(ld, saved);
      ADD_FAILURE() << "a double state restored into Engine<long double>";
    } catch (const CheckpointError& x) {
      EXPECT_NE(std::string(x.what()).find("number type double"), std::string::npos) << x.what();
    }
  }
  // Another MPFR precision.
  if constexpr (std::is_same_v<T, number::Mpfr>) {
    number::set_mpfr_bits(256);
    Engine<T> wider(config);
    EXPECT_THROW(restore_engine_state(wider, saved), CheckpointError);
    number::set_mpfr_bits(128);
  }
}

TEST(CheckpointFile, RoundTripAndRefusals) {
  const CheckpointContent c{"double", "{\"a\": 1}", std::string("state\0bytes", 11)};
  const std::string bytes = encode_checkpoint(c);
  const CheckpointContent back = decode_checkpoint(bytes);
  EXPECT_EQ(back.number, c.number);
  EXPECT_EQ(back.header, c.header);
  EXPECT_EQ(back.state, c.state);
  auto refused = [](const std::string& b, const std::string& expect) {
    try {
      decode_checkpoint(b);
      ADD_FAILURE() << "accepted, expected: " << expect;
    } catch (const CheckpointError& x) {
      EXPECT_NE(std::string(x.what()).find(expect), std::string::npos) << x.what();
    }
  };
  for (std::size_t k = 20; k < bytes.size(); ++k) {
    std::string flipped = bytes;
    flipped[k] = static_cast<char>(flipped[k] ^ 0x10);
    refused(flipped, "checksum");
  }
  refused(bytes.substr(0, bytes.size() - 1), "truncated");
  refused(bytes.substr(0, 10), "truncated");
  refused(bytes + "z", "after the end");
  std::string magic = bytes;
  magic[0] = 'X';
  refused(magic, "bad magic");
  refused("{\"json\": true}", "bad magic");
  std::string version = bytes;
  version[8] = 9;
  refused(version, "format version 9");
}

}  // namespace
}  // namespace kinetri::kinetic
