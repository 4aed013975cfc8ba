# Writes a C++ source holding the text of every configs/profiles/*.yaml.
# Run as: cmake -DPROFILE_DIR=... -DOUTPUT=... -P embed_profiles.cmake
file(GLOB profiles ${PROFILE_DIR}/*.yaml)
list(SORT profiles)
set(body "")
foreach(profile ${profiles})
  get_filename_component(name ${profile} NAME)
  file(READ ${profile} text)
  string(APPEND body "      {\"${name}\", R\"mvprofile(${text})mvprofile\"},\n")
endforeach()
file(WRITE ${OUTPUT}.tmp "// Generated from configs/profiles/ by cmake/embed_profiles.cmake. Do not edit.
#include \"io/config/builtin_profiles.hpp\"

namespace mv::io {

const std::vector<BuiltinProfileText>& builtin_profile_texts() {
  static const std::vector<BuiltinProfileText> texts = {
${body}  };
  return texts;
}

}  // namespace mv::io
")
file(COPY_FILE ${OUTPUT}.tmp ${OUTPUT} ONLY_IF_DIFFERENT)
