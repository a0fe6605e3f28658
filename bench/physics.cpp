// Section 6: physics on the scene. The marble bowl (examples/marble_bowl.json) with 1 to 256 balls,
// stepped with collision against the scene (physics.collide_with_scene) and without it (the
// baseline: the same world, walls and balls only), timed alternately in the same run; the scene
// queries and the bodies touching the scene per step beside the times.
#include <sstream>

#include "physics/world.h"
#include "sections.h"

namespace sdfc::bench {

namespace {

constexpr int kMaxBalls = 256;

struct PhysicsRow {
  int count;
  Sample with_scene, walls_only;  // seconds per step
  double queries = 0, touching = 0, contacts_with = 0, contacts_without = 0;  // per step
};

}  // namespace

SectionReport run_physics(const BenchOptions& o, std::ostream& progress) {
  const std::vector<int> counts = o.quick ? std::vector<int>{1, 16, 64} : std::vector<int>{1, 4, 16, 64, 128, 256};
  const int settle = o.quick ? 60 : 240;    // steps before timing: the balls reach the bowl
  const int batch = o.quick ? 20 : 60;      // steps per timed run
  const int min_runs = 3, max_runs = o.quick ? 5 : 11;
  const double budget = o.quick ? 0.5 : 3.0;
  auto scene_with = [&](int count, bool collide) {
    return load_example(o, "marble_bowl", [&](nlohmann::json& doc) {
      doc["params"]["marbles"]["max_count"] = kMaxBalls;
      doc["physics"]["balls"]["count"] = count;
      doc["physics"]["collide_with_scene"] = collide;
    });
  };
  Progress p(progress, "physics", static_cast<int>(counts.size()));
  std::vector<PhysicsRow> rows;
  for (int count : counts) {
    p.step(std::to_string(count) + " balls");
    Scene with = scene_with(count, true), without = scene_with(count, false);
    auto a = physics::World::create(with, 1), b = physics::World::create(without, 1);
    a->run_steps(settle, 0);
    b->run_steps(settle, 0);
    PhysicsRow row{count, {}, {}};
    const long long queries_before = a->total_scene_queries();
    const long long ca = a->total_contact_points(), cb = b->total_contact_points();
    const long long steps_before = a->steps_taken(), steps_b = b->steps_taken();
    long long touching = 0;
    auto [ta, tb] = time_interleaved(
        [&] {
          for (int i = 0; i < batch; ++i) {
            a->step();
            touching += a->scene_contacts();
          }
        },
        [&] {
          for (int i = 0; i < batch; ++i) b->step();
        },
        1, min_runs, max_runs, budget);
    const double steps_a = static_cast<double>(a->steps_taken() - steps_before);
    const double steps_bb = static_cast<double>(b->steps_taken() - steps_b);
    for (Sample* s : {&ta, &tb}) {
      s->median /= batch;
      s->min /= batch;
      s->max /= batch;
    }
    row.with_scene = ta;
    row.walls_only = tb;
    row.queries = static_cast<double>(a->total_scene_queries() - queries_before) / steps_a;
    row.touching = static_cast<double>(touching) / steps_a;
    row.contacts_with = static_cast<double>(a->total_contact_points() - ca) / steps_a;
    row.contacts_without = static_cast<double>(b->total_contact_points() - cb) / steps_bb;
    rows.push_back(row);
    p.done(num(ta.median * 1e6, 3) + " us/step with the scene, " + num(tb.median * 1e6, 3) + " us without, " +
           num(row.queries, 3) + " queries/step");
  }

  CsvWriter csv(o.out_dir + "/physics.csv",
                {"balls", "with_scene_us_median", "with_scene_us_min", "with_scene_us_max", "walls_only_us_median",
                 "walls_only_us_min", "walls_only_us_max", "ratio", "scene_queries_per_step", "touching_per_step",
                 "contacts_per_step_with", "contacts_per_step_without"});
  std::ostringstream md;
  md << "`examples/marble_bowl.json` with `max_count` " << kMaxBalls << " and 1 to " << counts.back()
     << " balls, after " << settle << " settling steps; microseconds per fixed step (medians of runs of " << batch
     << " steps, the two worlds timed alternately), with collision against the scene (`collide_with_scene`) and "
        "without it (walls and balls only, the baseline). Queries: body centres whose distance and gradient "
        "were evaluated, per step; touching: bodies in contact with their surface patch; contacts: Bullet's "
        "contact points, all pairs.\n\n"
     << "| balls | with the scene, us/step | walls only, us/step | ratio | scene queries per step | touching | contacts with | contacts without |\n"
     << "|---|---|---|---|---|---|---|---|\n";
  for (const auto& r : rows) {
    double ratio = r.walls_only.median > 0 ? r.with_scene.median / r.walls_only.median : 0;
    csv.row({std::to_string(r.count), num(r.with_scene.median * 1e6), num(r.with_scene.min * 1e6), num(r.with_scene.max * 1e6),
             num(r.walls_only.median * 1e6), num(r.walls_only.min * 1e6), num(r.walls_only.max * 1e6), num(ratio),
             num(r.queries), num(r.touching), num(r.contacts_with), num(r.contacts_without)});
    md << "| " << r.count << " | " << num(r.with_scene.median * 1e6, 3) << " | " << num(r.walls_only.median * 1e6, 3) << " | "
       << num(ratio, 3) << "x | " << num(r.queries, 3) << " | " << num(r.touching, 3) << " | " << num(r.contacts_with, 3)
       << " | " << num(r.contacts_without, 3) << " |\n";
  }
  md << "\n";
  return {md.str(), {}};
}

}  // namespace sdfc::bench
