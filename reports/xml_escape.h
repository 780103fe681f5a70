// Text and attribute values escaped for XML and HTML (& < > " and '), for the report's HTML
// document and its SVG figures alike.
#pragma once

#include <string>

namespace obsverify::reports {

std::string XmlEscape(const std::string& s);

}  // namespace obsverify::reports
