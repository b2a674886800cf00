#include "tools/jointd/drive.hpp"

namespace jtf::tools {
namespace {

class SimDrive final : public Drive {
 public:
  explicit SimDrive(hal::sim::SimJoint& joint) : joint_(joint) {}
  void tick() override { joint_.tick(); }

 private:
  hal::sim::SimJoint& joint_;
};

}  // namespace

std::unique_ptr<Drive> make_drive(const std::string& spec, hal::sim::SimJoint& joint,
                                  std::string& error) {
  if (spec == "sim") return std::make_unique<SimDrive>(joint);
  error = "unknown drive '" + spec + "' (sim, or canopen:IFACE once built)";
  return nullptr;
}

}  // namespace jtf::tools
