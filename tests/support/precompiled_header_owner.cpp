// The owner of the suites' shared precompiled header (tests/CMakeLists.txt): a suite with no tests.
