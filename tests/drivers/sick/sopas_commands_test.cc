// SOPAS requests against the byte vectors of SICK's manual and a real
// TiM5xx start-up log, and answers against the recorded LMS5xx answers of
// ../shared/data/sick/lms5xx_cola_b_answers.json, in both dialects.

#include "drivers/sick/sopas_commands.h"

#include "absl/strings/str_cat.h"
#include "drivers/sick/cola_framing.h"
#include "drivers/sick/cola_writer.h"
#include "gtest/gtest.h"
#include "tests/drivers/sick/sick_capture.h"

namespace legd::sick {
namespace {

using testing::Bytes;
using testing::FromHex;

// The recorded answer to `command`, framed, checked and parsed.
Telegram RecordedAnswer(const std::string& command) {
  static const auto answers = testing::Lms5xxAnswers();
  const auto it = answers.find(command);
  EXPECT_NE(it, answers.end()) << command;
  if (it == answers.end()) return {};
  ColaFramer f(Dialect::kColaB);
  f.Append(Bytes(it->second));
  std::string payload;
  EXPECT_TRUE(f.Next(&payload)) << command << ": " << f.last_error();
  EXPECT_EQ(f.buffered(), 0u);
  auto t = ParseTelegram(Dialect::kColaB, payload);
  EXPECT_TRUE(t.ok()) << t.status();
  return t.ok() ? *t : Telegram{};
}

TEST(SopasCommandsTest, RequestsMatchTheManualAndTheStartupLog) {
  const Dialect b = Dialect::kColaB;
  // §D2: SetAccessMode 3 F4724744 is 23 payload bytes with checksum B3.
  EXPECT_EQ(FrameTelegram(b, SetAccessModeRequest(b, 3, kPasswordAuthorizedClient)),
            FromHex("0202020200000017") + "sMN SetAccessMode " + FromHex("03f4724744b3"));
  // sRN LMDscandata (manual, checksum 05) and sEN LMDscandata 1 (33).
  EXPECT_EQ(FrameTelegram(b, ReadRequest(b, "LMDscandata")),
            FromHex("020202020000000f73524e204c4d447363616e6461746105"));
  EXPECT_EQ(FrameTelegram(b, EventRequest(b, "LMDscandata", true)),
            FromHex("020202020000001173454e204c4d447363616e64617461200133"));
  // sMN Run 7 bytes / 19, sMN LMCstartmeas 16 / 68, sRN DeviceIdent 15 / 25.
  const auto length_and_checksum = [&](const std::string& payload) {
    const std::string f = FrameTelegram(b, payload);
    return std::make_pair(f.size() - 9, static_cast<uint8_t>(f.back()));
  };
  EXPECT_EQ(length_and_checksum(MethodRequest(b, "Run")), std::make_pair(size_t{7}, uint8_t{0x19}));
  EXPECT_EQ(length_and_checksum(MethodRequest(b, "LMCstartmeas")),
            std::make_pair(size_t{16}, uint8_t{0x68}));
  EXPECT_EQ(length_and_checksum(ReadRequest(b, "DeviceIdent")),
            std::make_pair(size_t{15}, uint8_t{0x25}));
  // CoLa-A: the same in text (§D5).
  const Dialect a = Dialect::kColaA;
  EXPECT_EQ(SetAccessModeRequest(a, 3, kPasswordAuthorizedClient), "sMN SetAccessMode 3 F4724744");
  EXPECT_EQ(EventRequest(a, "LMDscandata", true), "sEN LMDscandata 1");
  EXPECT_EQ(ReadRequest(a, "SCdevicestate"), "sRN SCdevicestate");
  EXPECT_EQ(PasswordHashFor(4), 0x81BE23AAu);
  EXPECT_EQ(PasswordHashFor(2), 0u);
}

TEST(SopasCommandsTest, RecordedMethodAndEventAnswers) {
  const Dialect b = Dialect::kColaB;
  const Telegram login = RecordedAnswer("sMN SetAccessMode");
  EXPECT_TRUE(CheckAnswer(login, "sMN", "SetAccessMode").ok());
  EXPECT_EQ(*DecodeByteResult(b, login), 1) << "login granted";
  const Telegram start = RecordedAnswer("sMN LMCstartmea");  // sic, the file's key
  EXPECT_TRUE(CheckAnswer(start, "sMN", "LMCstartmeas").ok());
  EXPECT_EQ(*DecodeByteResult(b, start), 0) << "0 = OK";
  const Telegram run = RecordedAnswer("sMN Run");
  EXPECT_TRUE(CheckAnswer(run, "sMN", "Run").ok());
  EXPECT_EQ(*DecodeByteResult(b, run), 1) << "1 = OK";
  const Telegram event = RecordedAnswer("sEN LMDscandata");
  EXPECT_TRUE(CheckAnswer(event, "sEN", "LMDscandata").ok());
  EXPECT_EQ(*DecodeByteResult(b, event), 1);
  // The answer to another request is not this one's.
  EXPECT_TRUE(absl::IsNotFound(CheckAnswer(event, "sMN", "Run")));
  EXPECT_TRUE(absl::IsNotFound(CheckAnswer(event, "sEN", "LFErec")));
}

TEST(SopasCommandsTest, RecordedReadAnswers) {
  const Dialect b = Dialect::kColaB;
  const Telegram state = RecordedAnswer("sRN SCdevicestate");
  EXPECT_TRUE(CheckAnswer(state, "sRN", "SCdevicestate").ok());
  // The recorded LMS5xx says 0 ("busy" in §D5) while it streams: a driver
  // must not insist on 1.
  EXPECT_EQ(*DecodeByteResult(b, state), kDeviceStateBusy);
  const Telegram fw = RecordedAnswer("sRN FirmwareVersion");
  EXPECT_EQ(*DecodeStringResult(b, fw), "V1.80    ");  // u16 length 9, padding kept
  const Telegram location = RecordedAnswer("sRN LocationName");
  EXPECT_EQ(*DecodeStringResult(b, location), "SN 18110550");
  // LMPoutputRange: one sector, 1667 (0.1667°) from -50000 to 1850000 - the
  // step and start angle of the real LMS511 scan telegram.
  auto range = DecodeOutputRange(b, RecordedAnswer("sRN LMPoutputRange"));
  ASSERT_TRUE(range.ok()) << range.status();
  ASSERT_EQ(range->size(), 1u);
  EXPECT_EQ((*range)[0].resolution, 1667u);
  EXPECT_EQ((*range)[0].start_angle, -50000);
  EXPECT_EQ((*range)[0].stop_angle, 1850000);
  // A byte result is exactly one byte.
  EXPECT_FALSE(DecodeByteResult(b, fw).ok());
}

TEST(SopasCommandsTest, WriteAnswersWithAndWithoutTheTrailingSpace) {
  // sWA LMDscandatacfg keeps the space after the name, sWA FREchoFilter
  // does not (both recorded): both are the answer, with no values.
  for (const char* name : {"LMDscandatacfg", "FREchoFilter", "EIHstCola", "LMPoutputRange"}) {
    const Telegram t = RecordedAnswer(absl::StrCat("sWN ", name));
    EXPECT_TRUE(CheckAnswer(t, "sWN", name).ok()) << name;
    EXPECT_TRUE(t.params.empty()) << name;
  }
}

TEST(SopasCommandsTest, EveryRecordedAnswerParses) {
  for (const auto& [command, frame] : testing::Lms5xxAnswers()) {
    ColaFramer f(Dialect::kColaB);
    f.Append(Bytes(frame));
    std::string payload;
    ASSERT_TRUE(f.Next(&payload)) << command << ": " << f.last_error();
    auto t = ParseTelegram(Dialect::kColaB, payload);
    ASSERT_TRUE(t.ok()) << command << ": " << t.status();
    EXPECT_EQ(t->type, AnswerType(command.substr(0, 3))) << command;
    EXPECT_EQ(t->name.substr(0, 5), command.substr(4, 5)) << command;
  }
}

TEST(SopasCommandsTest, ErrorsInBothDialects) {
  // CoLa-A: hex text ("sFA A" after a failed login, "sFA 11" for binary on
  // CoLa-A); CoLa-B: u16 without a space ("sFA\x00\x08", a real LMS1xx).
  auto a = ParseTelegram(Dialect::kColaA, "sFA A");
  ASSERT_TRUE(a.ok());
  EXPECT_TRUE(a->is_error());
  EXPECT_EQ(a->error_code, 0x0A);
  EXPECT_EQ(ParseTelegram(Dialect::kColaA, "sFA 11")->error_code, 0x11);
  auto b = ParseTelegram(Dialect::kColaB, std::string("sFA\x00\x08", 5));
  ASSERT_TRUE(b.ok());
  EXPECT_EQ(b->error_code, 8);
  const absl::Status s = CheckAnswer(*a, "sWN", "LMDscandatacfg");
  EXPECT_TRUE(absl::IsFailedPrecondition(s));
  EXPECT_NE(s.message().find("VARIABLE_WRITE_ACCESSDENIED"), std::string::npos) << s;
  EXPECT_STREQ(SopasErrorName(0x20), "ComplexArraysNotSupported");
  EXPECT_STREQ(SopasErrorName(0x1A), "ComplexArraysNotSupported");
  EXPECT_FALSE(ParseTelegram(Dialect::kColaB, "sFA").ok());
}

TEST(SopasCommandsTest, ColaAAnswersDecode) {
  const Dialect a = Dialect::kColaA;
  // §D5: the real LMS100 and TiM561 identities.
  auto lms = DecodeDeviceIdent(
      a, *ParseTelegram(a, "sRA DeviceIdent 10 LMS10x_FieldEval 10 V1.36-21.10.2010"));
  ASSERT_TRUE(lms.ok()) << lms.status();
  EXPECT_EQ(lms->type, "LMS10x_FieldEval");
  EXPECT_EQ(lms->version, "V1.36-21.10.2010");
  EXPECT_EQ(*DecodeByteResult(a, *ParseTelegram(a, "sAN SetAccessMode 1")), 1);
  EXPECT_EQ(*DecodeStringResult(a, *ParseTelegram(a, "sRA SerialNumber 8 16160456")), "16160456");
  auto range = DecodeOutputRange(a, *ParseTelegram(a, "sRA LMPoutputRange 1 D05 FFF92230 225510"));
  ASSERT_TRUE(range.ok());
  EXPECT_EQ((*range)[0].start_angle, -450000);
  EXPECT_EQ((*range)[0].stop_angle, 2250000);
  // CoLa-B DeviceIdent: two u16-length strings, through the writer.
  const Dialect b = Dialect::kColaB;
  const std::string payload =
      ColaWriter(b, "sRA", "DeviceIdent").String("TiM571").String("V2.60").payload();
  auto tim = DecodeDeviceIdent(b, *ParseTelegram(b, payload));
  ASSERT_TRUE(tim.ok());
  EXPECT_EQ(tim->type, "TiM571");
}

TEST(SopasCommandsTest, GarbageIsNotATelegram) {
  EXPECT_FALSE(ParseTelegram(Dialect::kColaA, "").ok());
  EXPECT_FALSE(ParseTelegram(Dialect::kColaA, "xyz abc").ok());
  EXPECT_FALSE(ParseTelegram(Dialect::kColaA, "sRA").ok());
  EXPECT_FALSE(ParseTelegram(Dialect::kColaA, "sRA  x").ok());
  EXPECT_FALSE(
      DecodeDeviceIdent(Dialect::kColaA, *ParseTelegram(Dialect::kColaA, "sRA DeviceIdent FF ab"))
          .ok());
}

}  // namespace
}  // namespace legd::sick
