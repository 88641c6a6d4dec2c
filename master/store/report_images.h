// `molecube-master report --images`: pictures without asking. The best
// creature of every Nth generation (and of the last), drawn headless by
// molecube-view into RUN_DIR/images/gen-GGGG.png, and a contact sheet of
// them all (ImageMagick's montage), images/contact-sheet.png; the
// dashboard shows them. Under Xvfb (xvfb-run) when there is no display.
#pragma once

#include <string>

namespace molecube {

// every <= 0: so that about 12 pictures span the run. A generation whose
// picture exists is not drawn again. False (with the reason logged) when a
// picture or the sheet could not be made.
bool WriteImages(const std::string& run_dir, const std::string& out_dir, int last_generation,
                 int every);

}  // namespace molecube
