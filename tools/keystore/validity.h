#pragma once

// When a certificate and its permissions are valid, and the two ways they are written:
// "2027-12-25 06:30:00 UTC" for people, "2027-12-25T06:30:00" in permissions XML.

#include <chrono>
#include <string>

namespace neurodmc::keystore {

using TimePoint = std::chrono::system_clock::time_point;

struct Validity {
  TimePoint not_before;
  TimePoint not_after;
};

/// How far a new validity starts in the past. Fast DDS reads the permissions' times as the
/// device's local time (std::mktime), and a device's clock may lag: a day covers every time
/// zone, so that permissions written in UTC are never "not yet valid" where they arrive.
inline constexpr std::chrono::hours kValidityBackdating{24};

/// From a day ago (kValidityBackdating) until @p days days from now.
Validity ValidityFromNow(int days);

/// "2027-12-25 06:30:00 UTC".
std::string FormatUtc(TimePoint time);

/// "2027-12-25T06:30:00" (UTC): the xs:dateTime of the permissions' validity.
std::string XmlDateTime(TimePoint time);

/// Reads @p text ("2027-12-25T06:30:00", anything after the seconds ignored) the way Fast DDS
/// 2.9 does: as local time (std::get_time, std::mktime). False if it does not parse.
bool ParseXmlDateTimeLikeFastDds(const std::string& text, TimePoint* time);

}  // namespace neurodmc::keystore
