// Proof that the double kernels never allocate once Model and Data<double> exist. This binary
// replaces the global operator new/delete (every form) and, because Eigen allocates through
// std::malloc rather than operator new, also malloc/calloc/realloc/posix_memalign/aligned_alloc/
// memalign (forwarding to glibc's __libc_* entry points). Both counters must stay at zero while the
// kernels run on a free-flyer robot, with inputs passed as pre-built Eigen::VectorXd.
#include <gtest/gtest.h>

#include <atomic>
#include <cerrno>
#include <cstdlib>
#include <new>
#include <random>

#include "dynamics/robot_cases.hpp"

// ---------------------------------------------------------------------------------------------
// Counting allocators. Counting is off except between AllocationCounter's start and stop.

namespace {
std::atomic<bool> g_counting{false};
std::atomic<long> g_new_calls{0};
std::atomic<long> g_malloc_calls{0};
inline void countNew() {
  if (g_counting.load(std::memory_order_relaxed)) g_new_calls.fetch_add(1, std::memory_order_relaxed);
}
inline void countMalloc() {
  if (g_counting.load(std::memory_order_relaxed)) g_malloc_calls.fetch_add(1, std::memory_order_relaxed);
}
}  // namespace

extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void* __libc_memalign(std::size_t, std::size_t);
void __libc_free(void*);

void* malloc(std::size_t n) noexcept {
  countMalloc();
  return __libc_malloc(n);
}
void* calloc(std::size_t n, std::size_t s) noexcept {
  countMalloc();
  return __libc_calloc(n, s);
}
void* realloc(void* p, std::size_t n) noexcept {
  countMalloc();
  return __libc_realloc(p, n);
}
void free(void* p) noexcept { __libc_free(p); }
void* memalign(std::size_t a, std::size_t n) noexcept {
  countMalloc();
  return __libc_memalign(a, n);
}
void* aligned_alloc(std::size_t a, std::size_t n) noexcept {
  countMalloc();
  return __libc_memalign(a, n);
}
int posix_memalign(void** out, std::size_t a, std::size_t n) noexcept {
  countMalloc();
  void* p = __libc_memalign(a, n);
  if (!p) return ENOMEM;
  *out = p;
  return 0;
}
}

namespace {
void* newImpl(std::size_t n) {
  countNew();
  if (void* p = __libc_malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void* newAlignedImpl(std::size_t n, std::align_val_t a) {
  countNew();
  if (void* p = __libc_memalign(static_cast<std::size_t>(a), n ? n : 1)) return p;
  throw std::bad_alloc();
}
}  // namespace

void* operator new(std::size_t n) { return newImpl(n); }
void* operator new[](std::size_t n) { return newImpl(n); }
void* operator new(std::size_t n, const std::nothrow_t&) noexcept {
  try {
    return newImpl(n);
  } catch (...) {
    return nullptr;
  }
}
void* operator new[](std::size_t n, const std::nothrow_t&) noexcept {
  try {
    return newImpl(n);
  } catch (...) {
    return nullptr;
  }
}
void* operator new(std::size_t n, std::align_val_t a) { return newAlignedImpl(n, a); }
void* operator new[](std::size_t n, std::align_val_t a) { return newAlignedImpl(n, a); }
void operator delete(void* p) noexcept { __libc_free(p); }
void operator delete[](void* p) noexcept { __libc_free(p); }
void operator delete(void* p, std::size_t) noexcept { __libc_free(p); }
void operator delete[](void* p, std::size_t) noexcept { __libc_free(p); }
void operator delete(void* p, std::align_val_t) noexcept { __libc_free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { __libc_free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { __libc_free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { __libc_free(p); }

namespace marmot {
namespace {

/// Counts allocations made while it is alive.
class AllocationCounter {
 public:
  AllocationCounter() {
    g_new_calls = 0;
    g_malloc_calls = 0;
    g_counting = true;
  }
  ~AllocationCounter() { g_counting = false; }
  long stop() {
    g_counting = false;
    return g_new_calls + g_malloc_calls;
  }
  static long newCalls() { return g_new_calls; }
  static long mallocCalls() { return g_malloc_calls; }
};

TEST(AllocationCounterSelfTest, CountsNewAndEigenAllocations) {
  long n = 0;
  {
    AllocationCounter counter;
    void* p = ::operator new(16);  // an explicit call cannot be elided
    ::operator delete(p);
    n = counter.stop();
  }
  EXPECT_EQ(n, 1);
  EXPECT_EQ(AllocationCounter::newCalls(), 1);
  {
    AllocationCounter counter;
    volatile int size = 17;
    Eigen::VectorXd x = Eigen::VectorXd::Zero(size);  // Eigen's aligned_malloc -> std::malloc
    x[3] = 1.0;
    n = counter.stop();
    EXPECT_EQ(x.sum(), 1.0);
  }
  EXPECT_GE(n, 1);
  EXPECT_GE(AllocationCounter::mallocCalls(), 1);
}

class NoAllocation : public ::testing::TestWithParam<test::RobotCase> {};

/// Runs `kernel` with counting on and expects no allocation; the name goes into the message.
template <class F>
void expectNoAllocation(const char* name, F&& kernel) {
  AllocationCounter counter;
  kernel();
  const long n = counter.stop();
  EXPECT_EQ(n, 0) << name << " allocated: " << AllocationCounter::newCalls() << " operator new, "
                  << AllocationCounter::mallocCalls() << " malloc-family calls";
}

TEST_P(NoAllocation, KernelsDoNotAllocateAfterDataIsBuilt) {
  MARMOT_LOAD_ROBOT_CASE(model, GetParam());
  ASSERT_TRUE(model.hasFreeFlyerRoot());
  Data<double> data(model);
  std::mt19937 rng(5);
  const Eigen::VectorXd q = randomConfiguration(model, rng);
  const Eigen::VectorXd v = test::randomTangent(model, rng);
  const Eigen::VectorXd a = test::randomTangent(model, rng);
  const Eigen::VectorXd tau = test::randomTangent(model, rng);
  Mat6X<double> J(6, model.nv);
  const FrameIndex frame = model.nframes() - 1;
  std::vector<FrameWrench<double>> wrenches;
  for (ReferenceFrame rf : {ReferenceFrame::Local, ReferenceFrame::World, ReferenceFrame::LocalWorldAligned})
    wrenches.push_back({frame, Force<double>(Vec3<double>(1, 2, 3), Vec3<double>(0.1, 0.2, 0.3)), rf});
  const std::span<const FrameWrench<double>> fext(wrenches);
  double sink = 0.0;  // results are used, so nothing is optimised away

  // No warm-up call: the very first call of each kernel must not allocate either.
  expectNoAllocation("forwardKinematics(q)", [&] { forwardKinematics<double>(model, data, q); });
  expectNoAllocation("forwardKinematics(q, v)", [&] { forwardKinematics<double>(model, data, q, v); });
  expectNoAllocation("forwardKinematics(q, v, a)", [&] { forwardKinematics<double>(model, data, q, v, a); });
  expectNoAllocation("updateFramePlacements", [&] { updateFramePlacements<double>(model, data); });
  expectNoAllocation("framePlacement / frameVelocity / frameAcceleration", [&] {
    sink += framePlacement<double>(model, data, frame).p.x();
    for (ReferenceFrame rf : {ReferenceFrame::Local, ReferenceFrame::World, ReferenceFrame::LocalWorldAligned}) {
      sink += frameVelocity<double>(model, data, frame, rf).v.x();
      sink += frameAcceleration<double>(model, data, frame, rf).v.x();
      sink += frameClassicalAcceleration<double>(model, data, frame, rf).v.x();
    }
  });
  expectNoAllocation("frameJdotV", [&] {
    for (ReferenceFrame rf : {ReferenceFrame::Local, ReferenceFrame::World, ReferenceFrame::LocalWorldAligned})
      sink += frameJdotV<double>(model, data, frame, rf).w.x();
  });
  expectNoAllocation("computeJointJacobians", [&] { computeJointJacobians<double>(model, data, q); });
  expectNoAllocation("frameJacobian", [&] {
    for (ReferenceFrame rf : {ReferenceFrame::Local, ReferenceFrame::World, ReferenceFrame::LocalWorldAligned}) {
      frameJacobian<double>(model, data, frame, rf, J);
      sink += J(0, 0);
    }
  });
  expectNoAllocation("rnea", [&] { sink += rnea<double>(model, data, q, v, a)[0]; });
  expectNoAllocation("rnea with FrameWrenches", [&] { sink += rnea<double>(model, data, q, v, a, fext)[0]; });
  expectNoAllocation("computeGeneralizedGravity", [&] { sink += computeGeneralizedGravity<double>(model, data, q)[0]; });
  expectNoAllocation("nonLinearEffects", [&] { sink += nonLinearEffects<double>(model, data, q, v)[0]; });
  expectNoAllocation("crba", [&] { sink += crba<double>(model, data, q)(0, 0); });
  expectNoAllocation("aba", [&] { sink += aba<double>(model, data, q, v, tau)[0]; });
  expectNoAllocation("aba with FrameWrenches", [&] { sink += aba<double>(model, data, q, v, tau, fext)[0]; });
  expectNoAllocation("centerOfMass(q)", [&] { sink += centerOfMass<double>(model, data, q).x(); });
  expectNoAllocation("centerOfMass(q, v)", [&] { sink += centerOfMass<double>(model, data, q, v).x(); });
  expectNoAllocation("jacobianCenterOfMass", [&] { sink += jacobianCenterOfMass<double>(model, data, q)(0, 0); });
  EXPECT_TRUE(std::isfinite(sink));
}

// Control: the hooks see allocations made inside the dynamics library, not only in this file.
TEST(AllocationCounterSelfTest, SeesAllocationsInsideTheLibrary) {
  const Model model = test::loadQuietly(test::projectModel("branched_arm.urdf"), true);
  const Eigen::VectorXd q = neutralConfiguration(model), v = Eigen::VectorXd::Zero(model.nv);
  AllocationCounter counter;
  const Eigen::VectorXd q1 = integrate(model, q, v);  // returns a new vector
  EXPECT_GE(counter.stop(), 1);
  EXPECT_EQ(q1.size(), model.nq);
}

INSTANTIATE_TEST_SUITE_P(FreeFlyers, NoAllocation,
                         ::testing::Values(test::RobotCase{"branched_arm_floating", "branched_arm.urdf", false, true},
                                           test::RobotCase{"solo12", "solo12.urdf", true, true},
                                           test::RobotCase{"talos_reduced", "talos_reduced.urdf", true, true}),
                         test::robotCaseName);

}  // namespace
}  // namespace marmot
