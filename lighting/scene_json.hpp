#pragma once
// The scene format (`docs/scene-format.md`) in and out of JSON.
//
// Reading validates everything: an unknown key, a value of the wrong type, a vector of the
// wrong length, a non-finite number or a value out of range is an InputError naming the file,
// the JSON path ("lights[1].spot.cutoff") and what was expected; a syntax error names the
// line and column. Nothing of a scene with an error is returned.

#include <string>

#include "lighting/scene.hpp"

namespace meshlit {

Scene read_scene_file(const std::string& path);

// `text` is the JSON; `name` stands for the file in errors.
Scene parse_scene(const std::string& text, const std::string& name);

// The scene as JSON that parse_scene reads back to the same Scene: every field written out
// (material overrides only where set), each number as the shortest text that reads back to the
// same double.
std::string scene_to_json(const Scene& scene);

}  // namespace meshlit
