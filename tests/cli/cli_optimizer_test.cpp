// The optimizer's record in report.json, through the skewframe command: the
// stationarity measure (projected gradient norms), the stop reason, the iteration
// counts (the 3D continuation included), the thread count read back (a .geo input is
// meshed by gmsh, whose initialization resets OpenMP's thread count), results that do
// not depend on the thread count, and the paper's scheme as printed (its c4 form in
// 2D, no continuation in 3D).
//
// The runs set OMP_WAIT_POLICY=passive: the tests share a two-core machine, and with
// the default active waiting an OpenMP thread that spins for a busy core makes a run of
// a few hundred triangles take tens of seconds. The policy changes neither the thread
// count nor the results.
#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>

#include "support/cli_run.h"
#include "support/test_domains.h"

namespace fs = std::filesystem;
using nlohmann::json;
using skewframe::test::CliRun;
using skewframe::test::TempDir;

namespace {

const std::string kCli = std::string("OMP_WAIT_POLICY=passive ") + SKEWFRAME_CLI;

// A 2 x 1 rectangle with a round hole (built-in kernel, about 340 triangles).
const std::string kPlateGeo = skewframe::test::plate_with_hole_geo(0.12);

// A cylinder, radius 0.5, height 1 (OpenCASCADE; about 1,300 tets at --size 0.15).
const char* kCylinderGeo = R"(SetFactory("OpenCASCADE");
Cylinder(1) = {0, 0, 0, 0, 0, 1, 0.5};
)";

// Two such cylinders side by side: two connected components.
const char* kTwoCylindersGeo = R"(SetFactory("OpenCASCADE");
Cylinder(1) = {0, 0, 0, 0, 0, 1, 0.5};
Cylinder(2) = {3, 0, 0, 0, 0, 1, 0.5};
)";

struct FieldRun {
  json report;
  std::string field_txt;
};

// `skewframe field INPUT -o OUT ARGS -q`; the report and field.txt of a successful run.
FieldRun field(const TempDir& dir, const std::string& input, const std::string& out, const std::string& args) {
  const CliRun r = skewframe::test::run_cli(kCli, "field " + input + " -o " + dir.file(out) + " -q --history " + args, dir);
  FieldRun run;
  EXPECT_EQ(r.code, 0) << args << ": " << r.err;
  if (r.code != 0) return run;
  run.report = json::parse(skewframe::test::read_bytes(dir.file(out) + "/report.json"));
  run.field_txt = skewframe::test::read_bytes(dir.file(out) + "/field.txt");
  return run;
}

// Every file of two output folders but report.json (which records the thread count
// and the timings) is byte for byte the same: the writers run in parallel
// (io/field_files.cpp), each on files of its own.
void expect_same_outputs(const TempDir& dir, const std::string& a, const std::string& b) {
  int compared = 0;
  for (const auto& e : fs::directory_iterator(dir.file(a))) {
    const std::string name = e.path().filename().string();
    if (name == "report.json") continue;
    ASSERT_TRUE(fs::exists(dir.file(b) + "/" + name)) << name;
    EXPECT_TRUE(skewframe::test::read_bytes(e.path().string()) == skewframe::test::read_bytes(dir.file(b) + "/" + name))
        << name << " differs between " << a << " and " << b;
    ++compared;
  }
  EXPECT_GE(compared, 11);
}

// What every report says about the optimization, 2D and 3D.
void expect_optimizer_record(const json& j, const std::string& what) {
  ASSERT_TRUE(j.contains("optimality")) << what;
  const double g = j["optimality"]["projected_gradient_norm"].get<double>();
  const double g0 = j["optimality"]["initial_projected_gradient_norm"].get<double>();
  EXPECT_TRUE(std::isfinite(g)) << what;
  EXPECT_TRUE(std::isfinite(g0)) << what;
  EXPECT_GE(g, 0.0) << what;
  EXPECT_LE(g, g0) << what;
  ASSERT_TRUE(j["stop_reason"].is_string()) << what;
  EXPECT_FALSE(j["stop_reason"].get<std::string>().empty()) << what;
  EXPECT_EQ(j["stop_reason"], j["mbo"]["stop_reason"]) << what;
  const int kept = j["mbo"]["iterations"].get<int>();
  const int run = j["mbo"]["iterations_run"].get<int>();
  EXPECT_EQ(kept, static_cast<int>(j["iterations"].size())) << what;
  EXPECT_GE(run, kept) << what;
  int sum = 0;
  for (const auto& c : j["component_solves"]) sum += c["iterations_run"].get<int>();
  EXPECT_EQ(run, sum) << what;
  EXPECT_GE(j["mbo"]["rejected_steps"].get<int>(), 0) << what;
  EXPECT_GE(j["mbo"]["descent_evaluations"].get<int>(), 0) << what;
}

// The default (manifold) solver stops at a stationary point; the last descent
// iteration's recorded gradient norm is the reported one.
void expect_stationary(const json& j, const std::string& what) {
  const std::string stop = j["stop_reason"];
  EXPECT_TRUE(stop == "converged" || stop == "zero energy") << what << ": " << stop;
  const double g = j["optimality"]["projected_gradient_norm"].get<double>();
  const double g0 = j["optimality"]["initial_projected_gradient_norm"].get<double>();
  if (stop == "converged") {
    EXPECT_LE(g, 1e-4 * g0 * (1 + 1e-9)) << what;
    ASSERT_FALSE(j["iterations"].empty()) << what;
    const json& last = j["iterations"].back();
    ASSERT_TRUE(last.contains("projected_gradient_norm")) << what;
    EXPECT_NEAR(last["projected_gradient_norm"].get<double>(), g, 1e-9 * g0) << what;
  }
}

}  // namespace

TEST(CliOptimizer, Report2DRecordsStationarityStopReasonAndIterations) {
  TempDir dir;
  const std::string geo = skewframe::test::write_temp_file(dir, "plate.geo", kPlateGeo);
  const FieldRun r = field(dir, geo, "out", "--threads 1");
  const json& j = r.report;
  ASSERT_FALSE(j.is_null());
  expect_optimizer_record(j, "2D default");
  expect_stationary(j, "2D default");
  EXPECT_GT(j["optimality"]["initial_projected_gradient_norm"].get<double>(), 0.0);
  EXPECT_EQ(j["parameters"]["solver"], "manifold");
  EXPECT_EQ(j["parameters"]["init"], "polyvector");
  EXPECT_EQ(j["parameters"]["c4"], "equivariant");
  EXPECT_EQ(j["parameters"]["descent"], "gauss-newton");
  EXPECT_GT(j["mbo"]["descent_factorizations"].get<int>(), 0);
  // One component: every iteration that ran is a kept one or a rejected step.
  EXPECT_EQ(j["mbo"]["iterations_run"].get<int>(),
            j["mbo"]["iterations"].get<int>() + j["mbo"]["rejected_steps"].get<int>());
  EXPECT_LE(j["energy"]["final"].get<double>(), j["energy"]["initial"].get<double>());
}

TEST(CliOptimizer, DescentOptionIsObeyedAndRecorded) {
  TempDir dir;
  const std::string geo = skewframe::test::write_temp_file(dir, "plate.geo", kPlateGeo);
  const FieldRun lb = field(dir, geo, "lbfgs", "--threads 1 --descent lbfgs");
  ASSERT_FALSE(lb.report.is_null());
  EXPECT_EQ(lb.report["parameters"]["descent"], "lbfgs");
  EXPECT_EQ(lb.report["mbo"]["descent_factorizations"].get<int>(), 0);
  expect_stationary(lb.report, "2D --descent lbfgs");
  const CliRun bad = skewframe::test::run_cli(kCli, "field " + geo + " --descent nope -q -o " + dir.file("bad"), dir);
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.err.find("descent"), std::string::npos) << bad.err;
  EXPECT_FALSE(fs::exists(dir.file("bad")));
}

TEST(CliOptimizer, ThreadCountIsTheRequestAndDoesNotChangeTheField2D) {
  TempDir dir;
  const std::string geo = skewframe::test::write_temp_file(dir, "plate.geo", kPlateGeo);
  const FieldRun one = field(dir, geo, "t1", "--threads 1");
  const FieldRun two = field(dir, geo, "t2", "--threads 2");
  ASSERT_FALSE(one.report.is_null());
  ASSERT_FALSE(two.report.is_null());
  EXPECT_EQ(one.report["parameters"]["threads"], 1);
  EXPECT_EQ(two.report["parameters"]["threads"], 2);
  EXPECT_FALSE(one.field_txt.empty());
  EXPECT_TRUE(one.field_txt == two.field_txt) << "field.txt differs between 1 and 2 threads";
  expect_same_outputs(dir, "t1", "t2");
  EXPECT_EQ(one.report["energy"]["final"], two.report["energy"]["final"]);
  EXPECT_EQ(one.report["mbo"]["iterations_run"], two.report["mbo"]["iterations_run"]);
}

TEST(CliOptimizer, ThreadCountIsTheRequestAndDoesNotChangeTheField3D) {
  TempDir dir;
  const std::string geo = skewframe::test::write_temp_file(dir, "cylinder.geo", kCylinderGeo);
  const FieldRun one = field(dir, geo, "t1", "--size 0.15 --threads 1");
  const FieldRun two = field(dir, geo, "t2", "--size 0.15 --threads 2");
  ASSERT_FALSE(one.report.is_null());
  ASSERT_FALSE(two.report.is_null());
  EXPECT_EQ(one.report["dim"], 3);
  EXPECT_EQ(one.report["parameters"]["threads"], 1);
  EXPECT_EQ(two.report["parameters"]["threads"], 2);
  EXPECT_FALSE(one.field_txt.empty());
  EXPECT_TRUE(one.field_txt == two.field_txt) << "field.txt differs between 1 and 2 threads";
  expect_same_outputs(dir, "t1", "t2");
  EXPECT_EQ(one.report["energy"]["final"], two.report["energy"]["final"]);
}

TEST(CliOptimizer, DefaultThreadCountIsEveryCore) {
  TempDir dir;
  const std::string geo = skewframe::test::write_temp_file(dir, "plate.geo", kPlateGeo);
  const FieldRun r = field(dir, geo, "out", "");
  ASSERT_FALSE(r.report.is_null());
  const int procs = omp_get_num_procs();
  EXPECT_GE(procs, 1);
  EXPECT_EQ(r.report["parameters"]["threads"].get<int>(), procs)
      << "omp_get_num_procs " << procs << ", std::thread::hardware_concurrency "
      << std::thread::hardware_concurrency();
}

TEST(CliOptimizer, PaperSolver2DUsesTheEquation5C4Form) {
  TempDir dir;
  const std::string geo = skewframe::test::write_temp_file(dir, "plate.geo", kPlateGeo);
  const FieldRun r = field(dir, geo, "out", "--threads 1 --solver paper");
  const json& j = r.report;
  ASSERT_FALSE(j.is_null());
  EXPECT_EQ(j["parameters"]["solver"], "paper");
  EXPECT_EQ(j["parameters"]["c4"], "paper");  // the form in effect, though --c4 was not given
  expect_optimizer_record(j, "2D paper");
  const std::string stop = j["stop_reason"];
  EXPECT_TRUE(stop == "stalled" || stop == "zero energy" || stop == "iteration cap") << stop;
}

TEST(CliOptimizer, PaperSolver3DHasNoContinuation) {
  TempDir dir;
  const std::string geo = skewframe::test::write_temp_file(dir, "cylinder.geo", kCylinderGeo);
  const FieldRun r = field(dir, geo, "out", "--size 0.15 --threads 1 --solver paper");
  const json& j = r.report;
  ASSERT_FALSE(j.is_null());
  EXPECT_EQ(j["parameters"]["solver"], "paper");
  EXPECT_EQ(j["continuation"]["lambda"].get<double>(), 0.0);
  EXPECT_FALSE(j["continuation"]["accepted"].get<bool>());
  EXPECT_EQ(j["continuation"]["iterations_run"].get<int>(), 0);
  EXPECT_TRUE(j["continuation"]["iterations"].empty());
  expect_optimizer_record(j, "3D paper");
  EXPECT_EQ(j["mbo"]["iterations_run"].get<int>(), j["mbo"]["iterations"].get<int>());
}

TEST(CliOptimizer, IterationsRun3DCountsTheContinuation) {
  TempDir dir;
  const std::string geo = skewframe::test::write_temp_file(dir, "cylinder.geo", kCylinderGeo);
  const FieldRun r = field(dir, geo, "out", "--size 0.15 --threads 1");
  const json& j = r.report;
  ASSERT_FALSE(j.is_null());
  expect_optimizer_record(j, "3D default");
  EXPECT_DOUBLE_EQ(j["continuation"]["lambda"].get<double>(), 0.3);  // 0.3 x lambda 1
  const int cont_run = j["continuation"]["iterations_run"].get<int>();
  EXPECT_GT(cont_run, 0);
  EXPECT_EQ(j["parameters"]["continuation_check"].get<int>(), 100);
  EXPECT_DOUBLE_EQ(j["parameters"]["repair"]["energy_slack"].get<double>(), 0.05);  // the field's repair rule
  EXPECT_EQ(j["parameters"]["repair"]["max_iterations"].get<int>(), 300);
  EXPECT_TRUE(j["parameters"]["warm_start"].get<bool>());  // 3D: the monotone steps' CG starts warm
  EXPECT_GE(cont_run, static_cast<int>(j["continuation"]["iterations"].size()));
  // One component: the continuation stage, then the final stage's kept and rejected steps.
  EXPECT_EQ(j["mbo"]["iterations_run"].get<int>(),
            cont_run + j["mbo"]["iterations"].get<int>() + j["mbo"]["rejected_steps"].get<int>() +
                j["continuation"]["discarded_final_iterations"].get<int>());
  EXPECT_GE(j["mbo"]["iterations_run"].get<int>(),
            static_cast<int>(j["iterations"].size() + j["continuation"]["iterations"].size()));
  EXPECT_GE(j["mbo"]["iterations_run"].get<int>(),
            j["mbo"]["iterations"].get<int>() + j["continuation"]["iterations_run"].get<int>());
  // The final stage ends with the L-BFGS descent to its projected-gradient test
  // (MboOptions::final_descent), so the 3D default stops at a stationary point.
  EXPECT_EQ(j["stop_reason"], "converged");
  EXPECT_EQ(j["mbo"]["repair_descent"], "kept");
  expect_stationary(j, "3D default");
}

TEST(CliOptimizer, ContinuationIsAbandonedWhenItMakesFaults) {
  // A ball at the defaults: the low-lambda stage makes "other" singular edges the
  // orthogonal start does not have (docs/design-3d.md), so at the fault check (after 0.3
  // N and after N iterations, N = --continuation-check) it stops, and the final stage
  // runs from the initial field. With N = 20 the check at 6 finds no more faults yet.
  TempDir dir;
  const std::string geo = skewframe::test::write_temp_file(dir, "ball.geo", "SetFactory(\"OpenCASCADE\");\nSphere(1) = {0, 0, 0, 1};\n");
  const FieldRun r = field(dir, geo, "out", "--size 0.3 --threads 1 --continuation-check 20");
  const json& j = r.report;
  ASSERT_FALSE(j.is_null());
  EXPECT_EQ(j["parameters"]["continuation_check"].get<int>(), 20);
  EXPECT_EQ(j["continuation"]["stop_reason"], "abandoned");
  EXPECT_EQ(j["continuation"]["iterations"].size(), 20u);
  EXPECT_EQ(j["continuation"]["checkpoints"], json::array({6, 20}));  // the checks in effect
  EXPECT_FALSE(j["continuation"]["accepted"].get<bool>());
  EXPECT_TRUE(j["continuation"]["final_stage_from_initial_field_run"].get<bool>());
  EXPECT_EQ(j["continuation"]["iterations_run"].get<int>(), 20 + j["continuation"]["rejected_steps"].get<int>());
  // At the default (100) the fault check also runs at 30 iterations, 0.3 x 100, where
  // this ball already has its faults: abandoned there. The final stage runs from the
  // initial field either way, so the field is the same, in fewer iterations.
  const FieldRun d = field(dir, geo, "default", "--size 0.3 --threads 1");
  ASSERT_FALSE(d.report.is_null());
  EXPECT_EQ(d.report["continuation"]["stop_reason"], "abandoned");
  EXPECT_EQ(d.report["continuation"]["iterations"].size(), 30u);
  EXPECT_EQ(d.report["continuation"]["checkpoints"], json::array({30, 100}));
  EXPECT_EQ(d.report["energy"]["final"].get<double>(), j["energy"]["final"].get<double>());
  EXPECT_TRUE(d.field_txt == r.field_txt);
  const CliRun bad = skewframe::test::run_cli(kCli, "field " + geo + " --continuation-check -1 -q -o " + dir.file("bad"), dir);
  EXPECT_EQ(bad.code, 2);
}

TEST(CliOptimizer, IterationsRun3DSumsTheComponents) {
  TempDir dir;
  const std::string geo = skewframe::test::write_temp_file(dir, "two.geo", kTwoCylindersGeo);
  const FieldRun r = field(dir, geo, "out", "--size 0.2 --threads 1");
  const json& j = r.report;
  ASSERT_FALSE(j.is_null());
  EXPECT_EQ(j["components"], 2);
  ASSERT_EQ(j["component_solves"].size(), 2u);
  expect_optimizer_record(j, "3D two components");
  int sum = 0;
  for (const auto& c : j["component_solves"]) {
    EXPECT_GT(c["iterations_run"].get<int>(), c["iterations"].get<int>());  // the continuation ran
    sum += c["iterations_run"].get<int>();
  }
  EXPECT_EQ(j["mbo"]["iterations_run"].get<int>(), sum);
  EXPECT_GE(j["mbo"]["iterations_run"].get<int>(),
            static_cast<int>(j["iterations"].size() + j["continuation"]["iterations"].size()));
  EXPECT_GE(j["mbo"]["iterations_run"].get<int>(),
            j["mbo"]["iterations"].get<int>() + j["continuation"]["iterations_run"].get<int>());
}

TEST(CliOptimizer, ContinuationStageStopsAtItsOwnTolerance) {
  // --continuation-tolerance (default 1e-4) is the window rule of the continuation
  // stage alone: where that stage stalls, its last window decreased E by at most the
  // tolerance per iteration, and a tighter tolerance runs at least as many iterations.
  // An equilateral triangle prism from the orthogonal start (bench/hex/domains): its
  // continuation stalls, before the fault check at 100 iterations.
  TempDir dir;
  const std::string geo = skewframe::test::write_temp_file(dir, "prism.geo", R"(SetFactory("OpenCASCADE");
Point(1) = {0, 0, 0}; Point(2) = {1, 0, 0}; Point(3) = {0.5, Sqrt(3) / 2, 0};
Line(1) = {1, 2}; Line(2) = {2, 3}; Line(3) = {3, 1};
Curve Loop(1) = {1, 2, 3}; Plane Surface(1) = {1};
Extrude {0, 0, 0.5} { Surface{1}; }
)");
  const FieldRun loose = field(dir, geo, "loose", "--threads 1 --init smooth");
  const FieldRun tight = field(dir, geo, "tight", "--threads 1 --init smooth --continuation-tolerance 1e-7");
  ASSERT_FALSE(loose.report.is_null());
  ASSERT_FALSE(tight.report.is_null());
  EXPECT_DOUBLE_EQ(loose.report["parameters"]["continuation_tolerance"].get<double>(), 1e-4);
  EXPECT_DOUBLE_EQ(tight.report["parameters"]["continuation_tolerance"].get<double>(), 1e-7);
  EXPECT_DOUBLE_EQ(loose.report["parameters"]["tolerance"].get<double>(), 1e-5);  // the final stage's
  const json& c = loose.report["continuation"];
  EXPECT_GE(tight.report["continuation"]["iterations_run"].get<int>(), c["iterations_run"].get<int>());
  EXPECT_GT(tight.report["continuation"]["iterations_run"].get<int>(), c["iterations_run"].get<int>());
  ASSERT_EQ(c["stop_reason"], "stalled");
  {
    const json& its = c["iterations"];
    const int window = loose.report["parameters"]["window"].get<int>();
    ASSERT_GT(static_cast<int>(its.size()), window);
    const double last = its.back()["energy"].get<double>();
    const double before = its[its.size() - 1 - window]["energy"].get<double>();
    EXPECT_LE((before - last) / window, 1e-4 * last * (1 + 1e-9) + 1e-9);
  }
  const CliRun bad = skewframe::test::run_cli(kCli, "field " + geo + " --continuation-tolerance -1 -q -o " + dir.file("bad"), dir);
  EXPECT_EQ(bad.code, 2);
  EXPECT_FALSE(std::filesystem::exists(dir.file("bad")));
}
