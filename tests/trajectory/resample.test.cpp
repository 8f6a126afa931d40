// SPDX-License-Identifier: MIT
// Resampling: the not-a-knot spline is exact on cubics and 4th-order accurate, linear is exact on
// lines, the hold takes the left value; sample times, phases, bad input and the CSV writer.

#include <Eigen/Dense>
#include <catch2/catch.hpp>
#include <cmath>
#include <collo/trajectory/resample.hpp>
#include <collo/trajectory/stitch.hpp>
#include <filesystem>
#include <fstream>
#include <string>
#include "../support/error_matchers.hpp"

using Catch::Contains;

namespace {

double cubic(double t) { return 2 - 3 * t + 0.5 * t * t + 1.7 * t * t * t; }
double cubic_slope(double t) { return -3 + t + 5.1 * t * t; }

// Non-uniform knots, with a near-repeated pair, on [0, 2].
Eigen::VectorXd uneven_knots() {
  return (Eigen::VectorXd(8) << 0, 0.13, 0.4, 0.45, 0.9, 1.3, 1.31, 2.0).finished();
}

collo::Trajectory one_phase(Eigen::VectorXd t, Eigen::MatrixXd x, Eigen::MatrixXd u) {
  collo::Trajectory tr;
  tr.t = std::move(t);
  tr.x = std::move(x);
  tr.u = std::move(u);
  tr.phase_names = {"p"};
  tr.phase_of_row.assign(tr.t.size(), 0);
  return tr;
}

double max_spline_error_on_sin(int knots) {
  const Eigen::VectorXd t = Eigen::VectorXd::LinSpaced(knots, 0.0, 3.0);
  const collo::CubicSpline spline(t, t.array().sin().matrix());
  double worst = 0;
  for (int i = 0; i <= 3000; ++i) {
    const double s = 3.0 * i / 3000;
    worst = std::max(worst, std::abs(spline(s) - std::sin(s)));
  }
  return worst;
}

}  // namespace

TEST_CASE("the not-a-knot spline reproduces a cubic on uneven knots", "[trajectory][resample]") {
  // Four points is the fewest the not-a-knot conditions apply to.
  for (const Eigen::VectorXd& t :
       {uneven_knots(), Eigen::VectorXd(Eigen::Vector4d(0.1, 0.3, 0.35, 1.0))}) {
    CAPTURE(t.size());
    const collo::CubicSpline spline(t, t.unaryExpr(&cubic));
    for (int k = 0; k < t.size(); ++k) CHECK(spline.slopes()[k] == Approx(cubic_slope(t[k])));
    for (int i = 0; i <= 200; ++i) {
      const double s = t[0] + (t[t.size() - 1] - t[0]) * i / 200;
      CHECK(std::abs(spline(s) - cubic(s)) < 1e-10);
    }
  }
}

TEST_CASE("with fewer than four points the spline is the interpolating polynomial",
          "[trajectory][resample]") {
  const auto parabola = [](double t) { return 1 - 2 * t + 3 * t * t; };
  const Eigen::Vector3d t3(0, 0.2, 1.0);
  const collo::CubicSpline p(t3, t3.unaryExpr(parabola));
  for (double s : {0.0, 0.05, 0.2, 0.5, 0.99, 1.0}) CHECK(p(s) == Approx(parabola(s)));

  const collo::CubicSpline line(Eigen::Vector2d(1, 3), Eigen::Vector2d(2, 6));
  CHECK(line(2.0) == Approx(4.0));
  CHECK(line(2.5) == Approx(5.0));

  const collo::CubicSpline constant(Eigen::VectorXd::Constant(1, 4.0),
                                    Eigen::VectorXd::Constant(1, 7.0));
  CHECK(constant(4.0) == 7.0);
  CHECK(constant(100.0) == 7.0);
}

TEST_CASE("the spline of sin converges at fourth order", "[trajectory][resample]") {
  const double e10 = max_spline_error_on_sin(11), e20 = max_spline_error_on_sin(21),
               e40 = max_spline_error_on_sin(41);
  CAPTURE(e10, e20, e40);
  CHECK(e10 / e20 > 12);
  CHECK(e20 / e40 > 12);
  CHECK(e40 < 1e-6);
}

TEST_CASE("the tridiagonal solve pivots", "[trajectory][resample]") {
  // A zero first pivot: elimination without row swaps would divide by zero.
  const Eigen::Vector2d lower(1, 1), upper(1, 1);
  const Eigen::Vector3d diag(0, 0, 1), rhs(1, 2, 3);
  Eigen::Matrix3d A;
  A << 0, 1, 0,  //
      1, 0, 1,   //
      0, 1, 1;   //
  const Eigen::VectorXd s = collo::detail::solve_tridiagonal(lower, diag, upper, rhs);
  CHECK((A * s - rhs).norm() < 1e-14);
  CHECK(s.isApprox(A.fullPivLu().solve(rhs)));
}

TEST_CASE("resample: spline, linear and hold columns", "[trajectory][resample]") {
  const Eigen::VectorXd t = uneven_knots();
  Eigen::MatrixXd x(t.size(), 2), u(t.size(), 1);
  x.col(0) = t.unaryExpr(&cubic);
  x.col(1) = (0.5 - 4 * t.array()).matrix();
  u.col(0) = Eigen::VectorXd::LinSpaced(t.size(), 1.0, 8.0);  // 1, 2, .., 8
  collo::Trajectory source = one_phase(t, x, u);
  source.state_names = {"q", "qd"};
  source.control_names = {"tau"};

  const collo::Trajectory r = collo::resample(source, 100.0, collo::ResampleSpec::second_order(1));
  REQUIRE(r.rows() == 201);  // 0, 0.01, .., 2.0
  CHECK(r.x.cols() == 2);
  CHECK(r.state_names == source.state_names);
  CHECK(r.control_names == source.control_names);
  for (int i = 0; i < r.rows(); ++i) {
    const double s = i / 100.0;
    REQUIRE(r.t[i] == s);
    CHECK(std::abs(r.x(i, 0) - cubic(s)) < 1e-10);
    CHECK(std::abs(r.x(i, 1) - (0.5 - 4 * s)) < 1e-12);
    // Hold: the value of the knot at the left end of the interval s falls in.
    const long k = std::upper_bound(t.data(), t.data() + t.size(), s) - t.data() - 1;
    CHECK(r.u(i, 0) == u(k, 0));
  }
  // Spot checks of the rule, at knots 0.13 and 0.4 and just before them.
  CHECK(r.u(12, 0) == 1);   // t = 0.12
  CHECK(r.u(13, 0) == 2);   // t = 0.13, on the knot: the new interval
  CHECK(r.u(39, 0) == 2);   // t = 0.39
  CHECK(r.u(40, 0) == 3);   // t = 0.40
  CHECK(r.u(200, 0) == 8);  // the last sample takes the last row

  // Linear on a non-linear column is the chord, not the spline.
  collo::ResampleSpec linear{{collo::Interpolation::linear, collo::Interpolation::linear}, {}};
  const collo::Trajectory l = collo::resample(source, 100.0, linear);
  const double chord = cubic(0.9) + (cubic(1.3) - cubic(0.9)) * (1.0 - 0.9) / (1.3 - 0.9);
  CHECK(l.x(100, 0) == Approx(chord));
  CHECK(std::abs(chord - cubic(1.0)) > 0.01);

  // Controls can be interpolated too.
  collo::ResampleSpec linear_controls = linear;
  linear_controls.controls = {collo::Interpolation::linear};
  CHECK(collo::resample(source, 100.0, linear_controls).u(12, 0) == Approx(1 + 0.12 / 0.13));
}

TEST_CASE("sample times run from t0 at the rate up to the last time", "[trajectory][resample]") {
  const auto samples = [](double t0, double t_end, double rate) {
    const collo::Trajectory src =
        one_phase(Eigen::Vector2d(t0, t_end), Eigen::Vector2d(1, 2), Eigen::MatrixXd(2, 0));
    return collo::resample(src, rate, {{collo::Interpolation::linear}, {}});
  };
  CHECK(samples(0, 0.3, 10).rows() == 4);
  CHECK(samples(0, 0.35, 10).rows() == 4);
  CHECK(samples(0, 0.29, 10).rows() == 3);
  CHECK(samples(0, 0.6, 1000).rows() == 601);
  // Within 1e-12 of the last time counts as the last time, and is not extrapolated.
  const collo::Trajectory near = samples(0, 0.3 - 1e-13, 10);
  REQUIRE(near.rows() == 4);
  CHECK(near.t[3] == 0.3);
  CHECK(near.x(3, 0) == 2);
  // Samples are t0 + i / rate, not a running sum.
  const collo::Trajectory shifted = samples(2.5, 3.5, 1000);
  REQUIRE(shifted.rows() == 1001);
  CHECK(shifted.t[777] == 2.5 + 777 / 1000.0);
  // A single point gives a single sample.
  const collo::Trajectory single = collo::resample(
      one_phase(Eigen::VectorXd::Constant(1, 1.0), Eigen::MatrixXd::Constant(1, 1, 3.0),
                Eigen::MatrixXd::Constant(1, 1, 4.0)),
      50, {{collo::Interpolation::cubic_spline}, {}});
  REQUIRE(single.rows() == 1);
  CHECK(single.x(0, 0) == 3.0);
  CHECK(single.u(0, 0) == 4.0);
}

TEST_CASE("a resampled stitched trajectory switches phase at the junction",
          "[trajectory][resample]") {
  const Eigen::Vector3d t(0, 0.5, 1.0);
  collo::Trajectory a = one_phase(t, Eigen::Vector3d(0, 0.5, 1.0), Eigen::Vector3d(1, 1, 1));
  collo::Trajectory b = one_phase(t, Eigen::Vector3d(1.0, 1.5, 2.0), Eigen::Vector3d(2, 2, 2));
  a.phase_names = {"stance"};
  b.phase_names = {"flight"};
  const collo::Trajectory r =
      collo::resample(collo::stitch({a, b}), 10, {{collo::Interpolation::cubic_spline}, {}});
  REQUIRE(r.rows() == 21);
  CHECK(r.phase_names == std::vector<std::string>{"stance", "flight"});
  CHECK(r.phase_of_row[9] == 0);
  CHECK(r.phase_of_row[10] == 1);  // t = 1.0, the junction row is the next phase's
  CHECK(r.u(9, 0) == 1);
  CHECK(r.u(10, 0) == 2);
  for (int i = 0; i < r.rows(); ++i) CHECK(r.x(i, 0) == Approx(r.t[i]));
}

TEST_CASE("resample refuses bad input, naming it", "[trajectory][resample][errors]") {
  const collo::Trajectory src = one_phase(Eigen::Vector4d(0, 0.1, 0.2, 0.3),
                                          Eigen::MatrixXd::Zero(4, 2), Eigen::MatrixXd::Zero(4, 1));
  const collo::ResampleSpec spec = collo::ResampleSpec::second_order(1);
  CHECK_THROWS_WITH(collo::resample(src, 0, spec), Contains("rate_hz is 0") && Contains("> 0"));
  CHECK_THROWS_WITH(collo::resample(src, -5, spec), Contains("rate_hz is -5"));
  CHECK_THROWS_WITH(collo::resample(src, std::numeric_limits<double>::quiet_NaN(), spec),
                    Contains("rate_hz is nan"));
  // 1e12 Hz over 0.3 s would be 3e11 samples: refused before any is made.
  CHECK_THROWS_MATCHES(collo::resample(src, 1e12, spec), collo::Error,
                       collo_test::MessageContains("rate_hz 1e+12 over 0.3 s is") &&
                           collo_test::MessageContains("(expected at most 1e7)"));
  CHECK_THROWS_WITH(
      collo::resample(src, 100, collo::ResampleSpec{{collo::Interpolation::linear}, {}}),
      Contains("ResampleSpec::states has size 1") && Contains("expected 2"));
  collo::ResampleSpec two_controls = spec;
  two_controls.controls = {collo::Interpolation::hold, collo::Interpolation::hold};
  CHECK_THROWS_WITH(collo::resample(src, 100, two_controls),
                    Contains("ResampleSpec::controls has size 2") && Contains("expected 0 or 1"));

  collo::Trajectory repeated = src;
  repeated.t[2] = repeated.t[1];
  CHECK_THROWS_WITH(collo::resample(repeated, 100, spec),
                    Contains("source.t is not strictly increasing at index 2"));
  collo::Trajectory backwards = src;
  backwards.t[3] = 0.05;
  CHECK_THROWS_WITH(collo::resample(backwards, 100, spec), Contains("at index 3"));
  collo::Trajectory inf_time = src;
  inf_time.t[1] = std::numeric_limits<double>::infinity();
  CHECK_THROWS_WITH(collo::resample(inf_time, 100, spec),
                    Contains("source.t[1] is inf") && Contains("finite"));
  collo::Trajectory short_x = src;
  short_x.x.resize(3, 2);
  CHECK_THROWS_WITH(collo::resample(short_x, 100, spec),
                    Contains("source: x has 3 rows") && Contains("expected 4"));

  CHECK_THROWS_WITH(collo::CubicSpline(Eigen::Vector3d(0, 1, 1), Eigen::Vector3d(0, 1, 2)),
                    Contains("t is not strictly increasing at index 2"));
  CHECK_THROWS_WITH(collo::CubicSpline(Eigen::Vector3d(0, 1, 2), Eigen::Vector2d(0, 1)),
                    Contains("CubicSpline values y has size 2") && Contains("expected 3"));
  CHECK_THROWS_WITH(collo::ResampleSpec::second_order(-1), Contains("nq is -1"));
}

TEST_CASE("write_csv writes a header and every row, atomically", "[trajectory][csv]") {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / "collo-trajectory-test";
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "traj.csv").string();
  std::filesystem::remove(path);

  collo::Trajectory tr = one_phase(Eigen::Vector3d(0, 0.5, 1.25), Eigen::MatrixXd::Zero(3, 2),
                                   Eigen::MatrixXd::Zero(3, 1));
  tr.x << 1, 2, 3, 4, 5, 6;
  tr.u << 7, 8, 9;
  tr.phase_names = {"stance A"};
  collo::write_csv(tr, path, {"x_b", "dx_b"}, {"tau"});
  CHECK_FALSE(std::filesystem::exists(path + ".tmp"));
  {
    std::ifstream in(path);
    std::string line;
    std::getline(in, line);
    CHECK(line == "t,phase,x_b,dx_b,tau");
    std::getline(in, line);
    CHECK(line == "0,stance A,1,2,7");
    std::getline(in, line);
    CHECK(line == "0.5,stance A,3,4,8");
    std::getline(in, line);
    CHECK(line == "1.25,stance A,5,6,9");
    CHECK_FALSE(std::getline(in, line));
  }

  // Default names: the trajectory's own, else x0.., u0...
  tr.state_names = {"p", "v"};
  collo::write_csv(tr, path);
  {
    std::ifstream in(path);
    std::string line;
    std::getline(in, line);
    CHECK(line == "t,phase,p,v,u0");
  }

  CHECK_THROWS_WITH(collo::write_csv(tr, path, {"only"}),
                    Contains("state_names has size 1") && Contains("expected 2"));
  tr.phase_names = {"a,b"};
  CHECK_THROWS_WITH(collo::write_csv(tr, path), Contains("phase name 'a,b'"));
  const std::string nowhere = "/nonexistent-collo-dir/traj.csv";
  CHECK_THROWS_WITH(collo::write_csv(one_phase(Eigen::Vector2d(0, 1), Eigen::MatrixXd::Zero(2, 1),
                                               Eigen::MatrixXd(2, 0)),
                                     nowhere),
                    Contains("cannot open '/nonexistent-collo-dir/traj.csv.tmp'"));
  CHECK_FALSE(std::filesystem::exists(nowhere));

  // A directory in the way of the rename: the error is reported and the temporary removed.
  const std::string blocked = (dir / "blocked").string();
  std::filesystem::create_directories(std::filesystem::path(blocked) / "inside");
  CHECK_THROWS_WITH(collo::write_csv(one_phase(Eigen::Vector2d(0, 1), Eigen::MatrixXd::Zero(2, 1),
                                               Eigen::MatrixXd(2, 0)),
                                     blocked),
                    Contains("cannot rename"));
  CHECK_FALSE(std::filesystem::exists(blocked + ".tmp"));
  std::filesystem::remove_all(dir);
}
