# Engine tests: deterministic policies and accounting, realtime smoke tests.
mcdt_add_gtest(mcdt_engine_tests SOURCES deterministic_test.cpp realtime_test.cpp ports_test.cpp)
