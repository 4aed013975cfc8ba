#pragma once
// Acclaim ASF (skeleton) + AMC (motion) reading, the CMU database's native format.
// Converted to the same Skeleton/channel representation as BVH: one joint per bone,
// placed at the bone's start, rotating by C * M * C^T (C = the bone's `axis`), with
// channels ordered so that composing them left to right gives M.
//
// Conventions (method notes' reading of Acclaim, made explicit):
// - `axis a b c ORDER`: a, b, c are the angles about X, Y, Z; ORDER (any permutation of
//   XYZ) is the order they apply in, first letter first: XYZ gives C = Rz(c) Ry(b) Rx(a).
//   The root's `orientation` composes by the root's `axis ORDER` the same way.
// - dof `rx ry rz` gives M = Rz Ry Rx, so channels are the dof list reversed
//   (Zrotation Yrotation Xrotation). For the root's `order`, translations keep their slots
//   and only the rotations are reversed: TX TY TZ RX RY RZ -> Xposition Yposition
//   Zposition Zrotation Yrotation Xrotation (translations just add).
// - A joint sits at its bone's start: offset = parent bone's unit direction times length
//   (zero for children of the root; the root's offset is its `position`); a leaf bone's
//   tip is its end_site. Directions are renormalised (the files print six digits).
// - `:units angle rad` converts ASF angles to degrees. AMC values are degrees unless the
//   AMC header says `:RADIANS`; they are stored in degrees either way.
// - Bone dofs tx/ty/tz/l are rejected (CMU never uses them). Unknown keys inside a section
//   (limits, bodymass, ...) and unknown sections are ignored.
// - AMC frame numbers may start anywhere but must be consecutive; every bone with dofs
//   must appear once per frame, in any order; a bone without dofs may appear with no values.
// Lines end in LF, CRLF or CR; a UTF-8 BOM and '#' comments are accepted. Numbers are
// parsed with std::from_chars; every malformed input throws ParseError with file:line.

#include <string>
#include <string_view>

#include "engine/skeleton/skeleton.hpp"
#include "io/motion/parse_error.hpp"

namespace mv::io {

/// Parses ASF text into a skeleton. Offsets are in ASF length units (bone length times
/// the bone direction, as written); Skeleton::metres_per_unit = 0.0254 / `:units length`.
Skeleton parse_asf(std::string_view text, const std::string& source_name);
Skeleton read_asf(const std::string& path);

/// Parses AMC text against `skeleton`. AMC carries no frame rate: `fps` is recorded.
Motion parse_amc(std::string_view text, const Skeleton& skeleton, double fps, const std::string& source_name);
Motion read_amc(const std::string& path, const Skeleton& skeleton, double fps = 120.0);

}  // namespace mv::io
