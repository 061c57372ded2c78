#include <algorithm>
#include <iterator>
#include <mutex>
#include <optional>
#include <stdexcept>

#if defined(__GLIBC__)
#include <malloc.h>
#endif

#include "swarmcare/config/robot_config.h"
#include "swarmcare/launcher/run.h"
#include "swarmcare/perception/depth_processor.h"
#include "swarmcare/perception_service/settings.h"
#include "swarmcare/robot_node/robot_node_core.h"
#include "swarmcare/services/lockstep.h"
#include "swarmcare/supervisor/supervisor_core.h"
#include "swarmcare/transport/in_process_bus.h"

namespace swarmcare::launcher {

namespace {
constexpr double kTickS = static_cast<double>(services::kTickPeriodNs) * 1e-9;  // lockstep.h

// Every depth frame (614 KB at 640x480) is copied into its reader's queue and freed after the
// perception service took it, 67 times per simulated second. With glibc's default (dynamic)
// thresholds a freed frame at the top of a worker thread's heap is trimmed (madvise) and the next
// copy faults its 150 pages in again: that cost 15-20 % of a batch run (bench_batch profile). Fixed
// thresholds keep freed frames in the heap for reuse. Process-wide, set once; glibc only.
void KeepFreedFramesInHeap() {
#if defined(__GLIBC__)
  static std::once_flag once;
  std::call_once(once, [] {
    mallopt(M_MMAP_THRESHOLD, 32 * 1024 * 1024);   // the largest value glibc accepts
    mallopt(M_TRIM_THRESHOLD, 256 * 1024 * 1024);  // trim only beyond 256 MB of free top
  });
#endif
}
}  // namespace

struct InProcessRun::Impl {
  Impl(const simulator::SimulationSetup& s, const InProcessOptions& options) : setup(s) {
    if (setup.mode != simulator::SimulationMode::kLockstep)
      throw std::invalid_argument("an in-process run is lockstep only");
    KeepFreedFramesInHeap();
    transport::InProcessBus::Options bus_options;
    // SampleInfo stamps from simulated time, so even those are reproducible.
    bus_options.clock_ns = [this] { return services::TickTimeNs(sim ? sim->current_tick() : 0); };
    bus = std::make_unique<transport::InProcessBus>(bus_options);
    simulator::SimulatorOptions sim_options;
    sim = std::make_unique<simulator::Simulator>(setup, *bus, sim_options);
    // The same supervisors as a multi-process run: they assign the roles before tick 1.
    for (const SupervisorPlan& plan : PlanSupervisors(setup)) {
      supervisor::SupervisorSettings settings = supervisor::MakeSupervisorSettings(plan.config, "plan");
      settings.lockstep = true;
      supervisors.push_back(std::make_unique<supervisor::SupervisorCore>(*bus, settings));
    }
    for (const RobotPlan& plan : PlanNodes(setup)) {
      const config::RobotConfig robot = config::LoadRobotConfig(plan.node.robot_config());
      robot_node::NodeSettings node = robot_node::MakeNodeSettings(plan.node, robot, "plan");
      node.lockstep = true;
      nodes.push_back(std::make_unique<robot_node::RobotNodeCore>(*bus, node));
      if (plan.with_perception) {
        perception_service::ServiceSettings p =
            perception_service::MakeServiceSettings(plan.perception, robot, "plan");
        p.lockstep = true;
        perceptions.push_back(std::make_unique<perception_service::PerceptionServiceCore>(*bus, p));
        if (options.render_only_perceived_pixels && setup.kinect_enabled)
          AddFootprint(perception::DepthSectorProcessor(p.perception)
                           .FootprintFor(setup.kinect.width, setup.kinect.height));
      }
    }
    if (footprint) sim->SetDepthPixelSubset(footprint);
  }

  // The union of the perception services' footprints: every robot's frame is exact wherever any
  // of them reads (the services' settings may differ by robot configuration).
  void AddFootprint(const perception::DepthSectorProcessor::GridFootprint& f) {
    auto merge = [](std::vector<int>& into, const std::vector<int>& more) {
      std::vector<int> merged;
      std::set_union(into.begin(), into.end(), more.begin(), more.end(), std::back_inserter(merged));
      into = std::move(merged);
    };
    if (f.rows.empty() || f.columns.empty()) return;  // a frame too small for a grid: nothing read
    if (!footprint) footprint.emplace();
    merge(footprint->rows, f.rows);
    merge(footprint->columns, f.columns);
    merge(footprint->thin_rows, f.thin_rows);
    merge(footprint->thin_columns, f.thin_columns);
  }

  simulator::RunResult Run() {
    const auto total = static_cast<std::uint64_t>(std::llround(setup.duration_s / kTickS));
    simulator::RunResult result;
    for (auto& s : supervisors) s->Step(0);  // the assignments, before tick 1
    while (sim->current_tick() < total) {
      const std::uint64_t k = sim->AdvanceTick();
      for (auto& p : perceptions) p->Poll();
      // Leaders before followers is not needed for determinism (followers read their leader's
      // pose of tick k-1, lockstep.h); plan order is kept anyway.
      for (auto& n : nodes) {
        if (!n->InputsReady(k))
          throw std::logic_error("in-process run: a node lacks its inputs at tick " + std::to_string(k));
        n->Step(services::TickTimeNs(k), k);
      }
      if (!sim->PollReplies())
        throw std::logic_error("in-process run: replies incomplete at tick " + std::to_string(k));
      for (auto& s : supervisors) s->Step(services::TickTimeNs(k));  // formation health
    }
    result.ticks = sim->current_tick();
    result.simulated_s = static_cast<double>(result.ticks) * kTickS;
    return result;
  }

  simulator::SimulationSetup setup;
  std::unique_ptr<transport::InProcessBus> bus;
  std::unique_ptr<simulator::Simulator> sim;
  std::vector<std::unique_ptr<robot_node::RobotNodeCore>> nodes;
  std::vector<std::unique_ptr<perception_service::PerceptionServiceCore>> perceptions;
  std::vector<std::unique_ptr<supervisor::SupervisorCore>> supervisors;
  std::optional<world::DepthRenderer::PixelSubset> footprint;
};

InProcessRun::InProcessRun(const simulator::SimulationSetup& setup, const InProcessOptions& options)
    : impl_(std::make_unique<Impl>(setup, options)) {}
InProcessRun::~InProcessRun() {
  // Endpoints before their bus.
  if (impl_) {
    impl_->nodes.clear();
    impl_->perceptions.clear();
    impl_->supervisors.clear();
    impl_->sim.reset();
  }
}
simulator::RunResult InProcessRun::Run() { return impl_->Run(); }
const simulator::Simulator& InProcessRun::simulator() const { return *impl_->sim; }

}  // namespace swarmcare::launcher
