// Ez-Wheel codec against the protocol's frame tables and worked examples (see protocol.hpp).
#include <gtest/gtest.h>

#include <cmath>

#include "engrais/ezwheel/protocol.hpp"

namespace engrais::ezwheel {
namespace {

using B = Bytes;

TEST(EzWheelProtocol, ReadRequestMatchesTheSeedTable) {
  const B f = make_read_request(0x13, kAbsoluteVelocity);
  ASSERT_EQ(f.size(), 17u);  // bytes 0..16
  const B head{0xAA, 0x0F, 0x08, 0x13, 0x01, 0x0A, 0x00, 0x00,
               0x00, 0x01, 0x05, 0x00, 0x00, 0x04, 0x08, 0x02};
  EXPECT_EQ(B(f.begin(), f.end() - 1), head);
  // CRC: bytes 2..15 summed mod 256.
  unsigned sum = 0;
  for (std::size_t i = 2; i <= 15; ++i) sum += f[i];
  EXPECT_EQ(f[16], sum % 256);
  EXPECT_EQ(f[16], 0x3A);  // 08+13+01+0A+01+05+04+08+02 = 0x3A
}

TEST(EzWheelProtocol, BatteryAndStructureAddresses) {
  const B battery = make_read_request(0x10, kBatteryLevel);
  EXPECT_EQ(B(battery.begin() + 11, battery.begin() + 16), (B{0x01, 0x00, 0x06, 0x06, 0x01}));
  const B structure = make_read_request(0x10, kWheelStructure);
  EXPECT_EQ(B(structure.begin() + 11, structure.begin() + 16), (B{0x00, 0x00, 0x04, 0x06, 0x04}));
}

TEST(EzWheelProtocol, WriteRequestWithTheSeedVelocityExample) {
  // Seed: 0x15 0x00 0x64 0x01 = clockwise 0x164 = 356 = 35.6 km/h.
  const auto data = encode_velocity(Rotation::kClockwise, 356);
  EXPECT_EQ(B(data.begin(), data.end()), (B{0x15, 0x00, 0x64, 0x01}));
  const B f = make_write_request(0x1F, kSetVelocity, data);
  ASSERT_EQ(f.size(), 21u);
  const B head{0xAA, 0x13, 0x08, 0x1F, 0x00, 0x0E, 0x00, 0x00, 0x00, 0x02,
               0x05, 0x00, 0x00, 0x04, 0x07, 0x04, 0x15, 0x00, 0x64, 0x01};
  EXPECT_EQ(B(f.begin(), f.end() - 1), head);
  EXPECT_EQ(f.back(), checksum(f));
  EXPECT_EQ(make_velocity_request(0x1F, 35.6, true), f);
}

TEST(EzWheelProtocol, VelocityDirectionDependsOnTheSide) {
  // 10 km/h = 100 units.
  EXPECT_EQ(encode_velocity_kmh(10.0, true)[0], 0x15);
  EXPECT_EQ(encode_velocity_kmh(10.0, false)[0], 0x16);
  EXPECT_EQ(encode_velocity_kmh(-10.0, true)[0], 0x16);
  EXPECT_EQ(encode_velocity_kmh(-10.0, false)[0], 0x15);
  EXPECT_EQ(encode_velocity_kmh(10.0, true)[2], 100);
  // Saturates at the 10-bit field, never wraps; NaN becomes a stop.
  const auto big = encode_velocity_kmh(500.0, true);
  EXPECT_EQ(big[2] | (big[3] << 8), 1023);
  const auto nan = encode_velocity_kmh(std::nan(""), true);
  EXPECT_EQ(nan[2] | (nan[3] << 8), 0);
  EXPECT_THROW(make_read_request(0x20, kBatteryLevel), std::invalid_argument);
}

TEST(EzWheelProtocol, SessionIdCycles) {
  SessionCounter s;
  EXPECT_EQ(s.current(), 0x10);
  for (int i = 0; i < 15; ++i) s.advance();
  EXPECT_EQ(s.current(), 0x1F);
  s.advance();
  EXPECT_EQ(s.current(), 0x10);
}

Frame parse_one(const B& bytes) {
  FrameParser p;
  p.feed(bytes);
  auto f = p.next();
  EXPECT_TRUE(f.has_value());
  return f.value_or(Frame{});
}

TEST(EzWheelProtocol, DecodesCorrectAndErrorResponses) {
  const B velocity = make_read_response(0x12, B{0x42, 0x01});
  ASSERT_EQ(velocity.size(), 11u);
  EXPECT_EQ(velocity[1], 0x09);  // 0x07 + data size
  EXPECT_EQ(velocity[5], 0x04);  // 0x02 + data size
  auto r = decode_response(parse_one(velocity));
  ASSERT_TRUE(r);
  EXPECT_EQ(r->kind, ResponseKind::kReadData);
  EXPECT_EQ(r->session, 0x12);
  EXPECT_DOUBLE_EQ(decode_absolute_velocity_kmh(r->data), 32.2);

  const B battery = make_read_response(0x13, B{0x42});
  EXPECT_EQ(decode_battery_percent(decode_response(parse_one(battery))->data), 66);

  const B error = make_error_response(0x14);
  EXPECT_EQ(error, (B{0xAA, 0x07, 0x01, 0x14, 0x00, 0x02, 0xFF, 0x00, checksum(error)}));
  EXPECT_EQ(decode_response(parse_one(error))->kind, ResponseKind::kError);

  const B ack = make_write_ack(0x15);
  EXPECT_EQ(ack, (B{0xAA, 0x07, 0x01, 0x15, 0x00, 0x02, 0x42, 0x00, checksum(ack)}));
  EXPECT_EQ(decode_response(parse_one(ack))->kind, ResponseKind::kWriteAck);

  std::string why;
  EXPECT_FALSE(decode_response(parse_one(make_read_request(0x10, kBatteryLevel)), &why));
  EXPECT_NE(why.find("not a response"), std::string::npos) << why;
}

TEST(EzWheelProtocol, WheelStructureWorkedExample) {
  const WheelStructure w = decode_wheel_structure(B{0xC5, 0x08, 0x0A, 0x84});
  EXPECT_EQ(w.raw, 0x840A08C5u);
  EXPECT_EQ(w.direction, Rotation::kClockwise);
  EXPECT_TRUE(w.speed_mode);
  // The engine-brake bit is 0 here: the brake is not active (the protocol's bit table; one
  // description of it in prose reads the bit the other way round).
  EXPECT_FALSE(w.engine_brake);
  EXPECT_EQ(w.torque, 35);
  EXPECT_EQ(w.speed_decikmh, 10);  // 1 km/h
  EXPECT_TRUE(w.ok);
  EXPECT_EQ(w.charger_status, 0);
  EXPECT_EQ(w.battery_status, 0);
  EXPECT_THROW(decode_wheel_structure(B{1, 2, 3}), std::invalid_argument);
}

TEST(EzWheelProtocol, StreamingParserResynchronises) {
  const B a = make_write_ack(0x10);
  const B b = make_read_response(0x11, B{0x42, 0x01});
  B bad = make_read_response(0x12, B{0x42});
  bad.back() ^= 0xFF;
  const B c = make_error_response(0x13);
  B stream{0x00, 0x13, 0xAA, 0xFE, 0x55};  // garbage, including a sync with an impossible size
  stream.insert(stream.end(), a.begin(), a.end());
  stream.insert(stream.end(), bad.begin(), bad.end());
  stream.insert(stream.end(), b.begin(), b.end());
  stream.insert(stream.end(), c.begin(), c.end());
  stream.insert(stream.end(), a.begin(), a.begin() + 4);  // truncated tail

  FrameParser p;
  std::vector<std::uint8_t> sessions;
  for (std::uint8_t byte : stream) {  // one byte at a time: the worst chunking
    p.feed(std::span(&byte, 1));
    while (auto f = p.next()) sessions.push_back(f->session());
  }
  EXPECT_EQ(sessions, (std::vector<std::uint8_t>{0x10, 0x11, 0x13}));
  const auto errors = p.take_errors();
  bool crc = false;
  for (const auto& e : errors) crc |= e.what.find("CRC mismatch") != std::string::npos;
  EXPECT_TRUE(crc);
  EXPECT_GE(errors.size(), 2u);
  EXPECT_EQ(p.buffered(), 4u);  // the truncated frame waits for its end
}

TEST(EzWheelProtocol, RequestsRoundTripForTheSimulatedWheel) {
  const auto data = encode_velocity(Rotation::kCounterClockwise, 12);
  auto r = decode_request(parse_one(make_write_request(0x1A, kSetVelocity, data)));
  ASSERT_TRUE(r);
  EXPECT_EQ(r->session, 0x1A);
  EXPECT_EQ(r->type, kRequestWrite);
  EXPECT_EQ(r->data, (B{0x16, 0x00, 12, 0x00}));
}

TEST(EzWheelProtocol, ARequestWithASessionOutsideTheCycleIsNotARequest) {
  // Found by fuzz/ezwheel_fuzz.cpp: decoding took session 0x01, which no encoder may send.
  B frame = make_read_request(0x10, kBatteryLevel);
  frame[3] = 0x01;
  frame.back() = checksum(frame);
  std::string why;
  EXPECT_FALSE(decode_request(parse_one(frame), &why));
  EXPECT_NE(why.find("session 01 outside 0x10..0x1F"), std::string::npos) << why;
}

}  // namespace
}  // namespace engrais::ezwheel
