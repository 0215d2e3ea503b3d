#pragma once
// The scratch files and folders of outputs being written, so that an interrupted run can remove them
// (remove_scratch_on_interrupt() in rugosa/io.hpp).

#include <string>

namespace rugosa::io_detail {

// Records a scratch file or folder that exists now. Past 64 at once the extra ones are not recorded (an
// interrupt then leaves them; rugosa never has more than a handful).
void remember_scratch(const std::string& path);
// Forgets it once it has been renamed into place or removed.
void forget_scratch(const std::string& path);

}  // namespace rugosa::io_detail
