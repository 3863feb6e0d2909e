// The register codec: word orders with known bit patterns, the INT16 mirror's sentinel and
// saturation, ASCII packing, and a whole DeviceView encoded and read back by register name.
#include "orbitmon/modbus_map/register_codec.hpp"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

namespace orbitmon::modbus_map {
namespace {

TEST(RegisterCodec, FloatKnownBitPatterns) {
  std::uint16_t w[2];
  encode_f32(1.0f, WordOrder::abcd, w);  // 1.0f = 0x3F800000
  EXPECT_EQ(w[0], 0x3F80);
  EXPECT_EQ(w[1], 0x0000);
  encode_f32(1.0f, WordOrder::cdab, w);
  EXPECT_EQ(w[0], 0x0000);
  EXPECT_EQ(w[1], 0x3F80);
  encode_f32(-2.5f, WordOrder::abcd, w);  // -2.5f = 0xC0200000
  EXPECT_EQ(w[0], 0xC020);
  EXPECT_EQ(w[1], 0x0000);
  encode_f32(0.1f, WordOrder::abcd, w);  // 0.1f = 0x3DCCCCCD: both words differ
  EXPECT_EQ(w[0], 0x3DCC);
  EXPECT_EQ(w[1], 0xCCCD);
  encode_f32(0.1f, WordOrder::cdab, w);
  EXPECT_EQ(w[0], 0xCCCD);
  EXPECT_EQ(w[1], 0x3DCC);
}

TEST(RegisterCodec, FloatRoundTripsBitExactInBothOrders) {
  const float values[] = {0.0f,
                          -0.0f,
                          1.0f,
                          -1.0f,
                          3.14159265f,
                          1e-30f,
                          3.0e38f,
                          9.80665f,
                          std::numeric_limits<float>::denorm_min(),
                          std::numeric_limits<float>::infinity()};
  for (WordOrder order : {WordOrder::abcd, WordOrder::cdab}) {
    for (float v : values) {
      std::uint16_t w[2];
      encode_f32(v, order, w);
      const float back = decode_f32(w, order);
      EXPECT_EQ(std::bit_cast<std::uint32_t>(back), std::bit_cast<std::uint32_t>(v)) << v;
    }
  }
  std::uint16_t w[2];
  encode_f32(std::numeric_limits<float>::quiet_NaN(), WordOrder::abcd, w);
  EXPECT_TRUE(std::isnan(decode_f32(w, WordOrder::abcd)));
}

TEST(RegisterCodec, U32WordOrders) {
  std::uint16_t w[2];
  encode_u32(0x12345678u, WordOrder::abcd, w);
  EXPECT_EQ(w[0], 0x1234);
  EXPECT_EQ(w[1], 0x5678);
  EXPECT_EQ(decode_u32(w, WordOrder::abcd), 0x12345678u);
  encode_u32(0x12345678u, WordOrder::cdab, w);
  EXPECT_EQ(w[0], 0x5678);
  EXPECT_EQ(w[1], 0x1234);
  EXPECT_EQ(decode_u32(w, WordOrder::cdab), 0x12345678u);
  // Reading with the wrong order swaps the halves: what a PLC sees if it mismatches.
  EXPECT_EQ(decode_u32(w, WordOrder::abcd), 0x56781234u);
}

TEST(RegisterCodec, ScaledInt16RoundsSaturatesAndMarksNaN) {
  EXPECT_EQ(encode_scaled_i16(std::nan(""), 100), kInt16NotAvailable);
  EXPECT_EQ(encode_scaled_i16(12.345, 100), 1235);  // 1234.5 rounds away from zero
  EXPECT_EQ(encode_scaled_i16(-12.345, 100), static_cast<std::uint16_t>(-1235));
  EXPECT_EQ(encode_scaled_i16(0.0, 10000), 0);
  EXPECT_EQ(encode_scaled_i16(327.67, 100), 32767);
  EXPECT_EQ(encode_scaled_i16(1e9, 1), 32767);
  // Saturation stops at -32767: -32768 is the sentinel and must never mean a value.
  EXPECT_EQ(encode_scaled_i16(-1e9, 1), static_cast<std::uint16_t>(-32767));
  EXPECT_EQ(encode_scaled_i16(-32768.0, 1), static_cast<std::uint16_t>(-32767));
  EXPECT_EQ(encode_scaled_i16(std::numeric_limits<double>::infinity(), 1), 32767);
}

TEST(RegisterCodec, AsciiPacksHighByteFirstAndPadsWithNul) {
  std::vector<std::uint16_t> out(4, 0xFFFF);
  encode_ascii("abc", out);
  EXPECT_EQ(out[0], ('a' << 8) | 'b');
  EXPECT_EQ(out[1], 'c' << 8);
  EXPECT_EQ(out[2], 0);
  EXPECT_EQ(out[3], 0);
  encode_ascii("0123456789", out);  // longer than the field: cut at its end
  EXPECT_EQ(out[3], ('6' << 8) | '7');
}

TEST(RegisterCodec, DecodeValueMatchesEachType) {
  const RegisterDef* age = find_register("frame_age_ms");
  const RegisterDef* freq = find_register("frequency_hz");
  const RegisterDef* mirror = find_register("frequency_hz_i16");
  ASSERT_TRUE(age && freq && mirror);
  std::uint16_t w[2];
  encode_u32(70000, WordOrder::cdab, w);
  EXPECT_EQ(decode_value(*age, w, WordOrder::cdab), 70000.0);
  encode_f32(49.5f, WordOrder::abcd, w);
  EXPECT_EQ(decode_value(*freq, w, WordOrder::abcd), 49.5);
  w[0] = encode_scaled_i16(49.5, mirror->scale);
  EXPECT_DOUBLE_EQ(decode_value(*mirror, w, WordOrder::abcd), 49.5);
  w[0] = kInt16NotAvailable;
  EXPECT_TRUE(std::isnan(decode_value(*mirror, w, WordOrder::abcd)));
}

// A view whose values are all distinct and exactly representable as float.
DeviceView known_view(WordOrder order) {
  DeviceView v;
  v.word_order = order;
  v.live.frame_counter = 0x1'0000'0005ull;  // above 32 bits: the map shows the low 32
  v.live.status = 0x00054321u;
  v.live.orbit_type = core::OrbitType::elliptical;
  v.live.analysis_status = 0;
  v.live.frequency_hz = 24.75;
  v.live.axis_ratio = 0.5;
  v.live.phi_g_deg = -30.25;
  v.live.pc_amplitude = {2.5, 1.25, 0.0};
  v.live.tilt_total_deg = 1.5;
  v.live.temperature_c = 31.5;
  v.frame_age_ms = 70000;
  v.device.uptime_s = 123456;
  v.server.connections_active = 3;
  v.device.frames_published_late = 0x1'0000'0009ull;  // low 32 bits again
  v.commissioning.last_written.command = 1;
  v.commissioning.last_written.args[0] = 4;
  v.commissioning.last_written.seq = 77;
  v.commissioning.gain = {1.0, 0.5, 2.0};
  v.thresholds.inclination.warning_deg = 2.5;
  v.identity.serial_number = "SN-0042";
  return v;
}

double read_number(const std::vector<std::uint16_t>& regs, std::string_view name, WordOrder order) {
  const RegisterDef* d = find_register(name);
  EXPECT_NE(d, nullptr) << name;
  return d != nullptr ? decode_value(*d, &regs[d->address], order) : std::nan("");
}

TEST(RegisterCodec, EncodedViewDecodesBackByName) {
  for (WordOrder order : {WordOrder::abcd, WordOrder::cdab}) {
    const DeviceView view = known_view(order);
    std::vector<std::uint16_t> regs(map_end(), 0xBEEF);
    encode_view(view, regs);
    EXPECT_EQ(read_number(regs, "frame_counter", order), 5.0);
    EXPECT_EQ(read_number(regs, "status", order), 0x00054321u);
    EXPECT_EQ(read_number(regs, "orbit_type", order), 2.0);
    EXPECT_EQ(read_number(regs, "frame_age_ms", order), 70000.0);
    EXPECT_EQ(read_number(regs, "frequency_hz", order), 24.75);
    EXPECT_EQ(read_number(regs, "axis_ratio", order), 0.5);
    EXPECT_EQ(read_number(regs, "phi_g_deg", order), -30.25);
    EXPECT_EQ(read_number(regs, "pc1_amplitude_m_s2", order), 2.5);
    EXPECT_EQ(read_number(regs, "tilt_deg", order), 1.5);
    EXPECT_TRUE(std::isnan(read_number(regs, "kurtosis_x", order))) << "NaN stays NaN";
    EXPECT_EQ(read_number(regs, "uptime_s", order), 123456.0);
    EXPECT_EQ(read_number(regs, "connections_active", order), 3.0);
    EXPECT_EQ(read_number(regs, "frames_published_late", order), 9.0);
    EXPECT_EQ(read_number(regs, "command", order), 1.0);
    EXPECT_EQ(read_number(regs, "command_arg0", order), 4.0);
    EXPECT_EQ(read_number(regs, "command_seq", order), 77.0);
    EXPECT_EQ(read_number(regs, "calibration_gain_y", order), 0.5);
    EXPECT_EQ(read_number(regs, "inclination_warning_deg", order), 2.5);
    EXPECT_EQ(read_number(regs, "float_word_order", order), static_cast<double>(order));
    EXPECT_EQ(read_number(regs, "unlock_key", order), 0.0);
    // Mirrors decode to register / scale: exact where the value is a multiple of 1/scale.
    EXPECT_EQ(read_number(regs, "frequency_hz_i16", order), 24.8)
        << "frequency ×10 rounds 247.5 away from zero";
    EXPECT_EQ(read_number(regs, "phi_g_deg_i16", order), -30.25);
    EXPECT_EQ(read_number(regs, "temperature_c_i16", order), 31.5);
    EXPECT_EQ(regs[find_register("kurtosis_x_i16")->address], kInt16NotAvailable);
    EXPECT_EQ(read_number(regs, "frame_counter_u16", order), 5.0);
    EXPECT_EQ(read_number(regs, "status_lo", order), 0x4321);
    EXPECT_EQ(read_number(regs, "status_hi", order), 0x0005);
    EXPECT_EQ(read_number(regs, "orbit_type_u16", order), 2.0);
    EXPECT_EQ(read_number(regs, "frame_age_ms_u16", order), 65535.0) << "saturates";
    // ASCII: the serial number, NUL-padded.
    const RegisterDef* serial = find_register("serial_number");
    EXPECT_EQ(regs[serial->address], ('S' << 8) | 'N');
    EXPECT_EQ(regs[serial->address + 3], '2' << 8);
    EXPECT_EQ(regs[serial->address + serial->count - 1], 0);
    // Every mapped register was written (no 0xBEEF left); the gaps between blocks were not.
    for (std::uint16_t a = 0; a < map_end(); ++a) {
      if (register_at(a) != nullptr && regs[a] == 0xBEEF) ADD_FAILURE() << "unwritten " << a;
      if (register_at(a) == nullptr) {
        EXPECT_EQ(regs[a], 0xBEEF) << a;
      }
    }
  }
}

TEST(RegisterCodec, EncodeViewIgnoresATooSmallBuffer) {
  // A short buffer gets the registers that fit and nothing is written past its end.
  std::vector<std::uint16_t> regs(block_info(Block::live).address + 4, 0);
  encode_view(known_view(WordOrder::abcd), regs);
  EXPECT_EQ(regs[find_register("map_version")->address], kMapVersion);
  EXPECT_EQ(regs[100], 0x0000);
  EXPECT_EQ(regs[101], 0x0005);
}

}  // namespace
}  // namespace orbitmon::modbus_map
