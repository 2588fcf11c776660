#include "drivers/sick/emulator/sick_model.h"

#include "absl/strings/str_cat.h"

namespace legd::sick {

SickModel Tim571Model() {
  SickModel m;
  m.name = "tim571";
  m.device_type = "TiM571";
  m.version = "V2.60";  // as the real TiM5xx start-up log's FirmwareVersion
  m.serial_number = 0x1078AAA;
  return m;
}

SickModel Lms111Model() {
  SickModel m;
  m.name = "lms111";
  m.device_type = "LMS10x_FieldEval";  // the real LMS100's DeviceIdent
  m.version = "V1.36-21.10.2010";
  m.serial_number = 0x0AB12345;
  m.scan_frequency = 5000;
  m.measurement_frequency = 0x168;
  m.angular_step = 5000;
  m.points = 541;
  m.rssi_16bit = true;
  m.range_max_m = 20.0;
  return m;
}

SickModel Lms511Model() {
  SickModel m;
  m.name = "lms511";
  m.device_type = "LMS5xx";
  m.version = "V1.80";  // the recorded FirmwareVersion
  m.serial_number = 18110550;
  m.scan_frequency = 2500;
  m.measurement_frequency = 540;
  m.start_angle = -50000;
  m.angular_step = 1667;
  m.points = 1141;
  m.range_max_m = 80.0;
  return m;
}

absl::StatusOr<SickModel> SickModelByName(const std::string& name) {
  for (SickModel m : {Tim571Model(), Lms111Model(), Lms511Model()}) {
    if (m.name == name) return m;
  }
  return absl::InvalidArgumentError(
      absl::StrCat("unknown SICK model '", name, "' (known: tim571, lms111, lms511)"));
}

}  // namespace legd::sick
