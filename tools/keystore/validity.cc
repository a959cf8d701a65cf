#include "tools/keystore/validity.h"

#include <ctime>
#include <iomanip>
#include <sstream>

namespace neurodmc::keystore {

namespace {

std::string FormatGmTime(TimePoint time, const char* format) {
  const std::time_t seconds = std::chrono::system_clock::to_time_t(time);
  std::tm utc{};
  gmtime_r(&seconds, &utc);
  char buffer[64];
  return std::string(buffer, std::strftime(buffer, sizeof buffer, format, &utc));
}

}  // namespace

Validity ValidityFromNow(int days) {
  const TimePoint now = std::chrono::system_clock::now();
  return {now - kValidityBackdating, now + std::chrono::hours(24) * days};
}

std::string FormatUtc(TimePoint time) { return FormatGmTime(time, "%Y-%m-%d %H:%M:%S UTC"); }

std::string XmlDateTime(TimePoint time) { return FormatGmTime(time, "%Y-%m-%dT%H:%M:%S"); }

bool ParseXmlDateTimeLikeFastDds(const std::string& text, TimePoint* time) {
  std::tm local{};
  std::istringstream stream(text);
  stream >> std::get_time(&local, "%Y-%m-%dT%T");
  if (stream.fail()) return false;
  local.tm_isdst = 0;  // Fast DDS zeroes the whole struct tm
  const std::time_t seconds = std::mktime(&local);
  if (seconds == static_cast<std::time_t>(-1)) return false;
  *time = std::chrono::system_clock::from_time_t(seconds);
  return true;
}

}  // namespace neurodmc::keystore
