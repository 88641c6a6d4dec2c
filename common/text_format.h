// Reading protobuf text-format files with errors a person can act on:
// "FILE:LINE:COLUMN: message". The one place that drives the text parser.
#pragma once

#include <stdexcept>
#include <string>

#include <google/protobuf/message.h>

#include "common/input_error.h"

namespace molecube {

// The whole file as a string; throws InputError naming the path and errno.
std::string ReadFile(const std::string& path);

// Parses text into message; throws InputError "source:line:col: ..." for
// syntax errors, unknown fields and out-of-range values.
void ParseTextFormat(const std::string& text, const std::string& source,
                     google::protobuf::Message* message);

}  // namespace molecube
