// Whole-loop speed: simulated seconds per wall second (the `rtf` counter).
//  BM_FlightNoLidar: a 30 s obstacle-free flight, 1 kHz physics, MPC + PID,
//                    no LiDAR (target: 200x real time).
//  BM_PaperScenario: a paper scenario with the full VLP-16 at 10 Hz,
//                    clustering and APF (target: 25x real time).
//  BM_PhysicsStep:   one 1 kHz Bullet step of the vehicle hovering in S4's
//                    world (rotor forces, drag, broadphase, contacts).
#include "app/flight.hpp"
#include "scenario/scenario.hpp"
#include "sim/physics_world.hpp"
#include "sim/vehicle_model.hpp"

#include <benchmark/benchmark.h>

using namespace apfsim;

namespace {

scenario::Scenario load(const std::string& rel, const std::vector<scenario::Override>& ov) {
  scenario::Scenario s;
  if (!scenario::load_scenario(std::string(APFSIM_SOURCE_DIR) + "/" + rel, ov, &s).ok()) std::abort();
  return s;
}

void fly(benchmark::State& state, const scenario::Scenario& s) {
  double sim_s = 0;
  for (auto _ : state) {
    app::RunOptions o;
    app::RunResult r;
    if (!app::run_flight(s, o, &r).ok()) std::abort();
    sim_s += r.summary.sim_time_s;
    benchmark::DoNotOptimize(r.summary.path_length_m);
  }
  state.counters["rtf"] = benchmark::Counter(sim_s, benchmark::Counter::kIsRate);
  state.counters["sim_s"] = sim_s / state.iterations();
}

}  // namespace

static void BM_FlightNoLidar(benchmark::State& state) {
  // 70 m straight at 2 m/s: 37 s planned; fly for exactly 30 s of it.
  const auto s = load("tests/app/scenarios/free_3d.yaml",
                      {{"sensor.enabled", "false"}, {"mission.waypoints", "[[70, 0, 2]]"}, {"time_limit", "30"},
                       {"mission.goal_tolerance", "0.01"}});
  fly(state, s);
}
BENCHMARK(BM_FlightNoLidar)->Unit(benchmark::kMillisecond)->UseRealTime();

static void BM_PaperScenario(benchmark::State& state, const char* file) { fly(state, load(file, {})); }
BENCHMARK_CAPTURE(BM_PaperScenario, s1_wall, "scenarios/s1_wall.yaml")->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_PaperScenario, s2_small_obstacles, "scenarios/s2_small_obstacles.yaml")
    ->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_PaperScenario, s3_cylinders, "scenarios/s3_cylinders.yaml")
    ->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_PaperScenario, s4_maze, "scenarios/s4_maze.yaml")->Unit(benchmark::kMillisecond)->UseRealTime();

static void BM_PhysicsStep(benchmark::State& state) {
  const auto s = load("scenarios/s4_maze.yaml", {});
  sim::VehicleModel vehicle;
  if (!sim::load_vehicle_model(s.uav.urdf, s.uav.rotors, &vehicle).ok()) std::abort();
  sim::PhysicsConfig pc;
  pc.rate_hz = s.sim.physics_rate_hz;
  sim::PhysicsWorld physics(vehicle, s.world(), pc);
  physics.reset(s.uav.start_W_m, s.uav.start_yaw_rad);
  const std::vector<double> hover(vehicle.params.rotors.size(), physics.hover_thrust_per_rotor_N());
  long k = 0;
  for (auto _ : state) {
    if (++k % 1000 == 0) physics.reset(s.uav.start_W_m, s.uav.start_yaw_rad);  // stay near the start
    physics.set_rotor_commands(hover);
    physics.step();
    benchmark::DoNotOptimize(physics.state().p_W_m.z());
  }
}
BENCHMARK(BM_PhysicsStep)->Unit(benchmark::kMicrosecond);

BENCHMARK_MAIN();
