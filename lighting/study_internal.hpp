#pragma once
// What the study's own files share (study_robustness.cpp, study_report.cpp), kept out of
// study.hpp's interface.

namespace meshlit {

// The forms study_robustness times, as the report's columns; defined in study_robustness.cpp.
extern const char* const kRobustnessForms[5];

}  // namespace meshlit
