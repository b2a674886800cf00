// Deliberately bad code, one defect per argument, built with the sanitizer build's flags
// (preset host-asan): each must end the process with the sanitizer's report. If a change to the
// build drops a sanitizer (a flag lost, recovery turned back on, the vptr check disabled), the
// matching ctest (sanitizer_catches_*) fails, so a green `tools/run.sh asan` means the checks ran.
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>

namespace {

struct Shape {
  virtual ~Shape() = default;
  virtual int sides() const { return 0; }
};
struct Triangle : Shape {
  int sides() const override { return 3; }
  int corners() const { return 3; }
};
struct Square : Shape {
  int sides() const override { return 4; }
};

// A heap read one element past the end: AddressSanitizer's heap-buffer-overflow.
int out_of_bounds_read(int length) {
  int* values = new int[static_cast<std::size_t>(length)]();
  const volatile int past_end = values[length];
  delete[] values;
  return past_end;
}

// INT_MAX + 1 in int: UndefinedBehaviorSanitizer's signed-integer-overflow.
int signed_overflow(int increment) {
  volatile int value = std::numeric_limits<int>::max();
  return value + increment;
}

// A Square called as a Triangle: the vptr check (it reads the dynamic type's type information).
int wrong_dynamic_type(const Shape& shape) { return static_cast<const Triangle&>(shape).corners(); }

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s out_of_bounds|signed_overflow|wrong_dynamic_type\n", argv[0]);
    return 2;
  }
  volatile int one = 1;  // not a constant: the compiler may not fold the defect away
  int result = 0;
  if (std::strcmp(argv[1], "out_of_bounds") == 0) {
    result = out_of_bounds_read(4 * one);
  } else if (std::strcmp(argv[1], "signed_overflow") == 0) {
    result = signed_overflow(one);
  } else if (std::strcmp(argv[1], "wrong_dynamic_type") == 0) {
    Square square;
    const Shape* shape = one ? static_cast<const Shape*>(&square) : nullptr;
    result = wrong_dynamic_type(*shape);
  } else {
    std::fprintf(stderr, "unknown defect '%s'\n", argv[1]);
    return 2;
  }
  std::printf("the defect ran unreported: %d\n", result);
  return 0;
}
