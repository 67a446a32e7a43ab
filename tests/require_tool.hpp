#pragma once
// VIDET_SKIP_WITHOUT(message): a test that needs an outside tool (a validator, a reader, a codec)
// skips with `message` where the tool is missing, except in a build configured with
// -DVIDET_REQUIRE_TEST_TOOLS=ON (scripts/setup.sh, hence CI), where the missing tool fails the
// test: a green suite there means every independent check really ran.
#include <gtest/gtest.h>

#if defined(VIDET_REQUIRE_TEST_TOOLS) && VIDET_REQUIRE_TEST_TOOLS
#define VIDET_SKIP_WITHOUT(message) \
    GTEST_FAIL() << message << " (required: this build was configured with VIDET_REQUIRE_TEST_TOOLS=ON)"
#else
#define VIDET_SKIP_WITHOUT(message) GTEST_SKIP() << message
#endif
