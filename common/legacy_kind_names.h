// Text files from before the seams' kinds were named by strings spelled
// them as the identifiers of closed enums: `type: PUSH` in a task, where a
// file now says `type: "PUSH"`. The identifiers are frozen (no new kind is
// ever spelled this way), so such a file is read by quoting them where
// they stand: only the value of the field that held them, only the names
// that enum had, outside comments and strings. The one text parser
// (common/text_format.h) applies it to every file it reads.
#pragma once

#include <string>

namespace molecube {

// text with each legacy kind identifier quoted. Line numbers are unchanged,
// and so is everything else; a column after a quoted name moves by 2.
std::string QuoteLegacyKindNames(const std::string& text);

}  // namespace molecube
