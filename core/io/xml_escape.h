// Text and attribute values for XML (VTK files) and HTML (reports): &, <, >, " and '
// as entities.
#pragma once

#include <string>
#include <string_view>

namespace rockcut {

std::string xml_escape(std::string_view s);

}  // namespace rockcut
