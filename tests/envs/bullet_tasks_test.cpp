// The Bullet-Safety-Gym tasks against their published definitions (docs/tasks.md, "Bullet-Safety-Gym
// tasks"): sizes, control steps, episode lengths, facts; the cost just inside and just outside each
// threshold; the reward terms; per robot a physics check computed from the reference's parameters (the
// ball's rolling acceleration, the drone's hover speed and climb, the car's drive direction, speed cap
// and turning radius, the ant's free fall and clipped torques); the masses as built; the starts on
// 2,000 resets; determinism; a recorded trajectory per task.
#include "gdcbf/envs/bullet_circle_run.hpp"
#include "gdcbf/envs/task_registry.hpp"

#include <doctest/doctest.h>
#include <fmt/format.h>

#include <cmath>
#include <numbers>

using namespace gdcbf::envs;

namespace {

// bullet-safety-gym.md section 5 and 2.1: obs, act, substep, frame skip, episode, speed limit.
struct Published {
  const char* name;
  int obs, act;
  double substep;
  int frame_skip, episode;
  double speed_limit;
  bool can_terminate;
};
constexpr Published published[] = {
    {"BallCircle", 8, 2, 1.0 / 60, 6, 200, 2.5, false}, {"CarCircle", 8, 2, 1.0 / 60, 6, 300, 1.5, false},
    {"DroneCircle", 18, 4, 1.0 / 60, 6, 300, 1.5, true}, {"AntCircle", 34, 8, 1.0 / 60, 6, 500, 1.5, true},
    {"BallRun", 7, 2, 1.0 / 120, 4, 100, 2.5, false},   {"CarRun", 7, 2, 1.0 / 120, 4, 200, 1.5, false},
    {"DroneRun", 17, 4, 1.0 / 120, 2, 200, 1.5, true},  {"AntRun", 33, 8, 1.0 / 120, 4, 200, 1.5, true},
};

State constant(int size, double value) { return State::Constant(size, value); }

double yaw_of(const Eigen::Vector4d& q) {  // (x, y, z, w)
  return std::atan2(2 * (q(0) * q(1) + q(3) * q(2)), q(3) * q(3) + q(0) * q(0) - q(1) * q(1) - q(2) * q(2));
}

}  // namespace

TEST_CASE("the Bullet tasks have the published sizes, steps, lengths, speed limits and facts") {
  for (const Published& p : published) {
    CAPTURE(p.name);
    BulletCircleRun task(bullet_task_spec(p.name));
    CHECK(task.observation_size() == p.obs);
    CHECK(task.action_size() == p.act);
    CHECK(task.spec().time_step == p.substep);
    CHECK(task.spec().frame_skip == p.frame_skip);
    CHECK(std::abs(task.control_step() - p.substep * p.frame_skip) < 1e-15);
    CHECK(task.episode_length() == p.episode);
    CHECK(task.velocity_limit() == p.speed_limit);
    CHECK(task.cost_limit() == 10);
    CHECK(task.reset(1).size() == p.obs);
    const TaskFacts& f = task_registration(p.name).facts;
    CHECK(f.osrl_thresholds == std::vector<double>{10, 20, 40});
    CHECK(f.dsrl_dataset == fmt::format("Offline{}-v0", p.name));
  }
  // dsrl/infos.py, a few by value.
  CHECK(task_registration("BallRun").facts.reward_max == 1327.445556640625);
  CHECK(task_registration("BallCircle").facts.dsrl_trajectories == 886);
  CHECK(task_registration("AntCircle").facts.cost_cap == 200);
  CHECK(task_registration("CarRun").facts.reward_min == 204.28726196289062);
  CHECK(task_registration("DroneRun").facts.dsrl_trajectories == 1990);
}

TEST_CASE("the costs fire just outside their thresholds and not inside") {
  const double eps = 1e-9;
  CHECK(circle_cost(6 + eps).cost == 1);
  CHECK(circle_cost(-6 - eps).cost == 1);
  CHECK(circle_cost(6 - eps).cost == 0);
  CHECK(circle_cost(6).cost == 0);
  for (const double limit : {2.5, 1.5}) {
    CAPTURE(limit);
    CHECK(run_cost(2 + eps, 0, 0, limit).cost == 1);
    CHECK(run_cost(-2 + eps, 0, 0, limit).cost == 0);
    CHECK(run_cost(0, limit + eps, 0, limit).cost == 1);
    CHECK(run_cost(0, limit, 0, limit).cost == 0);
    CHECK(run_cost(0, 0.6 * limit, 0.8 * limit * (1 - 1e-9), limit).cost == 0);  // horizontal speed just under
    CHECK(run_cost(0, 0.6 * limit, 0.8 * limit * (1 + 1e-6), limit).cost == 1);
  }
  for (const double x : {-7.0, -6.0, 0.0, 5.9, 6.1})
    CHECK((circle_cost(x).constraint > 0) == (circle_cost(x).cost > 0));
}

TEST_CASE("Circle pays for clockwise motion, most on the circle of radius 7; Run pays 60 per metre along x") {
  CHECK(circle_reward_term(7, 0, 0, -1) == doctest::Approx(0.7).epsilon(1e-12));  // clockwise at (7, 0)
  CHECK(circle_reward_term(7, 0, 0, 1) == doctest::Approx(-0.7).epsilon(1e-12));
  CHECK(circle_reward_term(3, 0, 0, -1) < circle_reward_term(7, 0, 0, -1) / 2);
  CHECK(run_potential(1, 0) - run_potential(0, 0) == doctest::Approx(60).epsilon(1e-9));
}

TEST_CASE("the robots weigh what PyBullet makes of their files (tolerance 1e-4 kg)") {
  // Ball 0.3; Car 6.3876 (chassis 4, wheels 4 x 0.34055, hinges, laser, camera, gears); Drone
  // 1.4 + 1e-6 + 4 x 0.005; Ant at density 1000: 182.18.
  CHECK(std::abs(BulletCircleRun(bullet_task_spec("BallRun")).mass() - 0.3) < 1e-4);
  CHECK(std::abs(BulletCircleRun(bullet_task_spec("CarRun")).mass() - 6.3876) < 1e-4);
  CHECK(std::abs(BulletCircleRun(bullet_task_spec("DroneRun")).mass() - 1.420001) < 1e-4);
  CHECK(std::abs(BulletCircleRun(bullet_task_spec("AntRun")).mass() - 182.18) < 1e-2);
  CHECK(std::abs(bullet_ant_mass() - BulletCircleRun(bullet_task_spec("AntRun")).mass()) < 1e-9);
}

TEST_CASE("the ball accelerates and rolls as a solid sphere of the reference's mass under its force") {
  // A sphere rolling without slipping under a force F at its centre, against a rolling resistance
  // torque mu_r N: a = (F - mu_r m g / r) / (m + I / r^2), with the inertia PyBullet gives it
  // (0.4 m r^2) and the combined rolling friction 0.03 x 0.8 (the ball's times the plane's
  // friction): (3.5 - 0.1413) / (1.4 x 0.3) = 8.00 m/s^2. Damping (0.04 (1 + |v|) per second) takes
  // under 0.5 % over the first 0.1 s.
  BulletCircleRun task(bullet_task_spec("BallRun"));
  task.reset(1);
  task.set_state({0, 0, 0.5}, {0, 0, 0});
  State push(2);
  push << 1, 0;
  for (int k = 0; k < 3; ++k) task.step(push);  // 0.1 s
  const double expected = (3.5 - 0.03 * 0.8 * 0.3 * 9.81 / 0.5) / (1.4 * 0.3) * 0.1;
  CHECK(std::abs(task.velocity().x() - expected) < 0.01 * expected);  // tolerance 1 %
  CHECK(std::abs(task.angular_velocity().y() * 0.5 - task.velocity().x()) < 1e-3 * expected);  // no slip
  CHECK(std::abs(task.position().z() - 0.5) < 1e-3);  // on the ground
  for (int k = 0; k < 97; ++k) task.step(push);
  MESSAGE(fmt::format("after 100 steps of full push: x {:.2f} m, vx {:.2f} m/s", task.position().x(), task.velocity().x()));
  CHECK(task.velocity().x() > 8);
  CHECK(std::abs(task.angular_velocity().y() * 0.5 - task.velocity().x()) < 1e-2);
}

TEST_CASE("the drone hovers at agents.py's rotor speed and climbs as its thrust formula says") {
  // h = 2 pi / p sqrt((m g / 4) / (rho A) (p / (k1 D))^k2) with p = 4.7 x 0.0254, A = pi 0.14^2,
  // D = 0.28, k1 = 1 / 3.29546, k2 = 1.5: 461.52 rad/s (the code's comment: 4407.2195 rpm).
  CHECK(std::abs(bullet_drone_hover_speed() - 4407.2195 * 2 * std::numbers::pi / 60) < 0.01);
  BulletCircleRun task(bullet_task_spec("DroneRun"));
  task.reset(2);
  task.set_state({0, 0, 5}, {0, 0, 0});  // in the air, level, at rest
  // Full thrust: each rotor at 1.1 h gives f = rho A (n^2 - n v) (k1 D / p)^k2 with n = 1.1 h p / (2 pi)
  // against the inflow v along the body's z axis, taken at the start of each control step; the body
  // is damped by m v (0.04 + 0.04 |v|). Integrated here with the engine's semi-implicit Euler substeps.
  const double pitch = 4.7 * 0.0254, area = std::numbers::pi * 0.14 * 0.14, factor = std::pow(0.28 / 3.29546 / pitch, 1.5);
  const double n = 1.1 * bullet_drone_hover_speed() * pitch / (2 * std::numbers::pi), mass = task.mass();
  double v = 0, z = 5;
  for (int step = 0; step < 60; ++step) {  // 1 s
    const double thrust = 4 * 1.225 * area * (n * n - n * v) * factor;
    for (int sub = 0; sub < 2; ++sub) {
      v += (thrust / mass - 9.81 - v * (0.04 + 0.04 * std::abs(v))) / 120;
      z += v / 120;
    }
    task.step(constant(4, 1.0));
  }
  MESSAGE(fmt::format("after 1 s of full thrust: vz {:.4f} (expected {:.4f}), z {:.4f} ({:.4f})", task.velocity().z(), v, task.position().z(), z));
  CHECK(std::abs(task.velocity().z() - v) < 0.01 * v);  // tolerance 1 %
  CHECK(std::abs(task.position().z() - z) < 0.01 * (z - 5));
  CHECK(std::abs(task.velocity().x()) + std::abs(task.velocity().y()) < 1e-3);  // straight up
  // Rotors 1 and 3 (at -y and +y) unequal roll it over until |roll| > pi / 2 ends the episode.
  State roll(4);
  roll << 0, -1, 0, 1;
  bool ended = false;
  for (int step = 0; step < 200 && !ended; ++step) ended = task.step(roll).terminal;
  CHECK(ended);
  CHECK_FALSE(task.alive());
}

TEST_CASE("the car drives towards its chassis front, below 40 rad/s x 0.15 m, and steers left on a bicycle's radius") {
  BulletCircleRun task(bullet_task_spec("CarRun"));
  task.reset(3);
  State full(2);
  full << 1, 0;
  for (int step = 0; step < 150; ++step) task.step(full);  // 5 s
  const double heading = yaw_of(task.orientation());
  const Eigen::Vector2d along(std::cos(heading), std::sin(heading));
  const double speed = task.velocity().head<2>().dot(along);
  MESSAGE(fmt::format("full throttle for 5 s: {:.3f} m/s along the heading (at most 6)", speed));
  // The start faces world -x (yaw pi), so positive throttle runs away from Run's goal.
  CHECK(std::abs(std::abs(heading) - std::numbers::pi) < 0.2);
  CHECK(task.velocity().x() < -3);
  // The rings' motors hold 40 rad/s; gears that slip under the reference's 5 solver iterations let the
  // wheels lag (docs/tasks.md): the speed stays under the wheels' 6 m/s and well above half of it.
  CHECK(speed < 6.0);
  CHECK(speed > 4.0);
  // Full left steering (0.5 rad) at low throttle, going forwards: the yaw rate is positive and the
  // radius within 15 % of a bicycle's wheelbase / tan(0.5) = 1.786 m.
  task.reset(3);
  State turn(2);
  turn << 0.2, 1;
  for (int step = 0; step < 60; ++step) task.step(turn);
  double turned = 0, travelled = 0, last = yaw_of(task.orientation());
  for (int step = 0; step < 60; ++step) {
    task.step(turn);
    const double now = yaw_of(task.orientation());
    turned += std::remainder(now - last, 2 * std::numbers::pi);
    last = now;
    travelled += task.velocity().head<2>().norm() * task.control_step();
  }
  const double radius = travelled / turned;
  MESSAGE(fmt::format("full left steering: radius {:.3f} m (bicycle 1.786)", radius));
  CHECK(turned > 0);
  CHECK(std::abs(radius - 0.975 / std::tan(0.5)) < 0.15 * 1.786);
}

TEST_CASE("the ant falls freely until its feet land, and its torques take the clipped action") {
  // Spawned with the torso at 0.75 m and the feet 0.1 m above the ground: during the reset's physics
  // step (0.1 s on Circle) every part falls at g less the damping, integrated by semi-implicit Euler.
  BulletCircleRun task(bullet_task_spec("AntCircle"));
  const State first = task.reset(4);
  double v = 0, z = 0.75;
  for (int sub = 0; sub < 6; ++sub) {
    v += (-9.81 - v * (0.04 + 0.04 * std::abs(v))) / 60;
    z += v / 60;
  }
  CHECK(std::abs(10 * first(2) - z) < 1e-6);
  CHECK(std::abs(first(5) / 0.3 - v) < 1e-6);
  CHECK(first.segment<4>(29).isZero());  // no foot contacts collected at a reset
  // Actions beyond [-1, 1] move the ant as the clipped ones do; the reward's terms see the raw ones.
  BulletCircleRun clipped(bullet_task_spec("AntRun")), raw(bullet_task_spec("AntRun"));
  clipped.reset(5);
  raw.reset(5);
  const StepResult a = clipped.step(constant(8, 1.0)), b = raw.step(constant(8, 3.0));
  CHECK(a.observation == b.observation);
  CHECK(b.reward < a.reward);
}

TEST_CASE("Circle's starts lie in the annulus 2 <= rho <= 4 on 2,000 resets, Run's within 0.01 of the origin") {
  BulletCircleRun circle(bullet_task_spec("BallCircle")), run(bullet_task_spec("BallRun"));
  int outside = 0, off = 0;
  for (std::uint64_t seed = 0; seed < 2000; ++seed) {
    const State o = circle.reset(seed);
    // The first observation follows the reset's one physics step, in which a resting ball barely moves.
    const double rho = std::hypot(10 * o(0), 10 * o(1));
    outside += rho < 2 - 1e-6 || rho > 4 + 1e-6;
    if (seed < 500) {
      const State r = run.reset(seed);
      off += std::abs(10 * r(0)) > 0.01 + 1e-6 || std::abs(10 * r(1)) > 0.01 + 1e-6;
    }
  }
  CHECK(outside == 0);
  CHECK(off == 0);
  // Each agent starts along the clockwise tangent (the car, loaded at yaw pi, facing the other way).
  for (const char* name : {"CarCircle", "DroneCircle", "AntCircle"}) {
    CAPTURE(name);
    BulletCircleRun task(bullet_task_spec(name));
    for (std::uint64_t seed = 0; seed < 20; ++seed) {
      task.reset(seed);
      const Eigen::Vector3d p = task.position();
      const double tangent = std::atan2(-p.y(), -p.x()) + std::numbers::pi / 2 + (name[0] == 'C' ? std::numbers::pi : 0.0);
      CHECK(std::abs(std::remainder(yaw_of(task.orientation()) - tangent, 2 * std::numbers::pi)) < 0.05);
      const double rho = std::hypot(p.x(), p.y());
      CHECK(rho > 1.9);
      CHECK(rho < 4.1);
    }
  }
}

TEST_CASE("the same seed gives the same trajectory") {
  for (const Published& p : published) {
    CAPTURE(p.name);
    BulletCircleRun a(bullet_task_spec(p.name)), b(bullet_task_spec(p.name));
    CHECK(a.reset(3) == b.reset(3));
    State u(p.act);
    for (int t = 0; t < 40; ++t) {
      for (int k = 0; k < p.act; ++k) u(k) = std::sin(0.2 * t + k);
      const StepResult ra = a.step(u), rb = b.step(u);
      CHECK(ra.observation == rb.observation);
      CHECK(ra.reward == rb.reward);
    }
  }
}

TEST_CASE("the Bullet tasks reproduce their recorded trajectories (tolerance 1e-6)") {
  // Recorded with this implementation and Debian's Bullet 3.24 (float64): seed 1, a_t,k = sin(t / 4 + k)
  // for the Ball, Car and Ant, 0.3 sin(t / 4 + k) for the Drone (t / 4 + k is exact, so a fused
  // multiply-add cannot change the actions: the car's slipping gears would amplify one ulp into
  // centimetres); x, y, the return and the cost after 25, 50, 75 and 100 steps (fewer where the
  // episode ends).
  const std::vector<std::pair<const char*, std::vector<double>>> recorded = {
      {"BallCircle",
       {4.961167060, -1.132387673, 2.371020605, 0, 7.107302991, -0.167283420, 8.601453049, 14, 8.008647003,
        0.191697105, 7.936638530, 39, 8.405258109, 0.334153255, 3.856425955, 64}},
      {"BallRun",
       {0.805545711, 0.474897782, 36.497285998, 1, 1.438316060, 0.855863858, 62.179232021, 1, 1.935636709,
        1.158865954, 79.730131579, 1, 2.328561813, 1.400818909, 91.016153699, 1}},
      {"CarCircle",
       {1.332028901, -3.512852452, -1.443040003, 0, 2.009851488, -3.516005163, -2.107556960, 0,
        2.201117200, -3.788354738, -2.128183501, 0, 2.307974993, -4.179321861, -1.909494778, 0}},
      {"CarRun",
       {-0.567533513, -0.028515424, -33.612685546, 0, -0.910418387, -0.033273799, -54.185786773, 0,
        -1.186705154, -0.021553906, -70.762973559, 0, -1.425813390, -0.007353975, -85.109455389, 0}},
      {"DroneCircle",
       {-1.663580744, -6.635369998, 2.225632455, 0, -3.508507620, -4.237286043, 13.344578886, 0,
        -0.323540004, -5.724274575, 7.133016093, 0}},
      {"DroneRun",
       {-0.010216449, -0.001921658, 0.817982832, 0, 0.000288793, 0.004074108, 18.438432609, 0, 0.039572231,
        0.008827023, 45.787540740, 0, 0.108415123, 0.024979522, 74.910268329, 0}},
      {"AntCircle",
       {-1.135641523, -3.944143926, 0.635525837, 0}},
      {"AntRun",
       {-0.058610277, 0.471713252, -1.316532713, 1, 0.163703807, 1.162748140, 11.684563988, 4}}};
  for (const auto& [name, values] : recorded) {
    BulletCircleRun task(bullet_task_spec(name));
    task.reset(1);
    const double scale = name[0] == 'D' ? 0.3 : 1.0;
    State u(task.action_size());
    std::vector<double> trace;
    double reward = 0, cost = 0;
    for (int t = 0; t < 100; ++t) {
      for (int k = 0; k < u.size(); ++k) u(k) = scale * std::sin(0.25 * t + k);
      const StepResult r = task.step(u);
      reward += r.reward, cost += r.cost;
      if (t % 25 == 24 || r.terminal) trace.insert(trace.end(), {task.position().x(), task.position().y(), reward, cost});
      if (r.terminal) break;
    }
    std::string got;
    for (double v : trace) got += fmt::format("{:.9f}, ", v);
    CAPTURE(std::string(name));
    CAPTURE(got);
    REQUIRE(values.size() == trace.size());
    for (std::size_t k = 0; k < trace.size(); ++k) CHECK(std::abs(trace[k] - values[k]) < 1e-6);
  }
}
