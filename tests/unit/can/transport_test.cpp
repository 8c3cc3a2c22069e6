// Transports that reach outside the process: cannelloni's UDP v2 format byte for byte, UDP on the
// loopback both ways, and SocketCAN (skipped where the kernel has no AF_CAN, as here).
#include <gtest/gtest.h>

#include "walkex/can/cannelloni.hpp"
#include "walkex/can/socketcan.hpp"

namespace walkex::can {
namespace {

TEST(Cannelloni, FormatVersion2ByteForByte) {
  Frame a;
  a.id = 0x123;
  a.length = 3;
  a.data[0] = 0xDE, a.data[1] = 0xAD, a.data[2] = 0xBE;
  Frame b;
  b.id = 0x18FEF100;
  b.extended = true;
  b.length = 0;
  const std::vector<std::uint8_t> bytes = encodeCannelloni({a, b}, 0x2A);
  // Header: version 2, op code 0 (DATA), sequence, count (2, big-endian); then per frame the
  // can_id (big-endian, CAN_EFF_FLAG for 29 bit), the length and the data.
  const std::vector<std::uint8_t> expected = {
      0x02, 0x00, 0x2A, 0x00, 0x02,                    // header
      0x00, 0x00, 0x01, 0x23, 0x03, 0xDE, 0xAD, 0xBE,  // 0x123, 3 bytes
      0x98, 0xFE, 0xF1, 0x00, 0x00};                   // 0x18FEF100 | EFF, empty
  EXPECT_EQ(bytes, expected);
  std::vector<Frame> back;
  std::uint8_t seq = 0;
  ASSERT_TRUE(decodeCannelloni(expected.data(), expected.size(), 1, back, &seq));
  EXPECT_EQ(seq, 0x2A);
  ASSERT_EQ(back.size(), 2u);
  EXPECT_EQ(back[0].id, 0x123u);
  EXPECT_FALSE(back[0].extended);
  EXPECT_EQ(back[0].length, 3);
  EXPECT_EQ(back[0].data[2], 0xBE);
  EXPECT_EQ(back[1].id, 0x18FEF100u);
  EXPECT_TRUE(back[1].extended);
  EXPECT_EQ(back[1].bus, 1);
  // Truncated, wrong version, CAN FD and trailing bytes are rejected.
  EXPECT_FALSE(decodeCannelloni(expected.data(), expected.size() - 1, 0, back));
  std::vector<std::uint8_t> v1 = expected;
  v1[0] = 1;
  EXPECT_FALSE(decodeCannelloni(v1.data(), v1.size(), 0, back));
  std::vector<std::uint8_t> fd = expected;
  fd[9] = 0x83;
  EXPECT_FALSE(decodeCannelloni(fd.data(), fd.size(), 0, back));
  std::vector<std::uint8_t> longer = expected;
  longer.push_back(0);
  EXPECT_FALSE(decodeCannelloni(longer.data(), longer.size(), 0, back));
}

TEST(UdpTransport, LoopbackBothWaysWithSequenceNumbers) {
  const int base = 21000 + static_cast<int>(getpid() % 2000) * 4;
  UdpEndpoints left{"127.0.0.1", {base, base + 2}, {base + 1, base + 3}};
  UdpEndpoints right{"127.0.0.1", {base + 1, base + 3}, {base, base + 2}};
  UdpTransport a(left), b(right);
  for (int k = 0; k < 10; ++k) {
    Frame f;
    f.id = 0x100 + static_cast<std::uint32_t>(k);
    f.length = 2;
    f.data[0] = static_cast<std::uint8_t>(k);
    f.bus = k % 2;
    ASSERT_TRUE(a.send(f));
  }
  Frame g;
  int got = 0;
  std::array<int, 2> per_bus{};
  while (b.receive(g, b.now() + 0.5)) {
    EXPECT_EQ(g.data[0], g.id - 0x100);
    EXPECT_EQ(g.bus, static_cast<int>(g.id - 0x100) % 2);
    ++per_bus[g.bus];
    if (++got == 10) break;
  }
  EXPECT_EQ(got, 10);
  EXPECT_EQ(per_bus[0], 5);
  EXPECT_EQ(b.sequenceGaps(0) + b.sequenceGaps(1), 0);
  Frame back;
  back.id = 0x7FF;
  back.bus = 1;
  ASSERT_TRUE(b.send(back));
  ASSERT_TRUE(a.receive(g, a.now() + 0.5));
  EXPECT_EQ(g.id, 0x7FFu);
  EXPECT_EQ(g.bus, 1);
}

TEST(SocketCan, OpensWhereTheKernelHasAfCan) {
  std::string why;
  if (!socketCanAvailable(&why))
    GTEST_SKIP() << "no SocketCAN here (" << why << "); runs where a vcan interface exists";
  try {
    SocketCanTransport t({"vcan0", "vcan1"});
    Frame f;
    f.id = 0x123;
    f.length = 1;
    EXPECT_TRUE(t.send(f));
  } catch (const std::runtime_error& e) {
    GTEST_SKIP() << "AF_CAN works but no vcan0/vcan1: " << e.what();
  }
}

TEST(SocketCan, ConstructorSaysWhyWithoutAfCan) {
  std::string why;
  if (socketCanAvailable(&why)) GTEST_SKIP() << "this kernel has AF_CAN";
  EXPECT_THROW(SocketCanTransport({"can0", "can1"}), SocketCanUnavailable);
  EXPECT_NE(why.find("socket(PF_CAN"), std::string::npos);
}

}  // namespace
}  // namespace walkex::can
