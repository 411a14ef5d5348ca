// SPDX-License-Identifier: GPL-3.0-or-later
#include "liggghts_version.h"

#include <catch2/catch.hpp>

using namespace LAMMPS_NS;

TEST_CASE("the version in a library file name", "[version]") {
  CHECK(library_file_version("/usr/lib/x86_64-linux-gnu/libliggghts.so.3.8.0") == "3.8.0");
  CHECK(library_file_version("/opt/liggghts/lib/libliggghts.so.3.7.10") == "3.7.10");
  CHECK(library_file_version("/home/u/LIGGGHTS/src/libliggghts.so").empty());
  CHECK(library_file_version("/usr/lib/libliggghts.so.3").empty());
}

TEST_CASE("the version in LIGGGHTS' version text", "[version]") {
  CHECK(version_text_version("Version LIGGGHTS-PUBLIC 3.8.0, compiled 2022-01-26-19:42:32 by buildd, git commit unknown") ==
        "3.8.0");
  CHECK(version_text_version("Version LIGGGHTS-PREMIUM 3.7.1, compiled today") == "3.7.1");
  CHECK(version_text_version("23 Nov 2013").empty());
}

TEST_CASE("a mismatch names both versions and what to do", "[version]") {
  CHECK(version_mismatch_message("3.8.0", "3.8.0", "x").empty());
  const std::string message = version_mismatch_message("3.7.0", "3.8.0", "/tmp/libliggghts.so.3.7.0");
  CHECK(message.find("built for LIGGGHTS 3.8.0 but runs with LIGGGHTS 3.7.0") != std::string::npos);
  CHECK(message.find("/tmp/libliggghts.so.3.7.0") != std::string::npos);
  CHECK(message.find("rebuild") != std::string::npos);
  CHECK(version_mismatch_message("", "3.8.0", "its version text: 23 Nov 2013").find("unknown version") !=
        std::string::npos);
}
