// main() of every test program: GoogleTest's, and one more rule. When a suite's
// SetUpTestSuite fails (an ASSERT in it), GoogleTest marks the suite's tests skipped; CTest,
// which gtest_discover_tests tells to take "[  SKIPPED ]" as a skip whatever the exit status,
// then reports them as skipped and "100% tests passed". Here each of those tests gets a failure
// of its own, so the run fails and names them.
#include <gtest/gtest.h>

namespace {

class SetUpFailureFailsTheTests : public ::testing::EmptyTestEventListener {
  void OnTestStart(const ::testing::TestInfo& test) override {
    const ::testing::TestSuite* suite = ::testing::UnitTest::GetInstance()->current_test_suite();
    if (suite && suite->ad_hoc_test_result().Failed())
      ADD_FAILURE_AT(test.file(), test.line())
          << "the set-up of test suite " << suite->name() << " failed (see above)";
  }
};

}  // namespace

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  ::testing::UnitTest::GetInstance()->listeners().Append(new SetUpFailureFailsTheTests);
  return RUN_ALL_TESTS();
}
