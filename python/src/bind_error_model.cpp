// Bindings of the SINS error model (rk4.hpp, trajectory.hpp, error_model.hpp), double precision.
// The Python layer (allanins/ins.py) adds engineering units, result objects and argument checks.
#include <pybind11/eigen.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <string>
#include <vector>

#include "allanins/error_model.hpp"
#include "allanins/trajectory.hpp"
#include "bind_common.hpp"

namespace py = pybind11;

namespace allanins::python {
namespace {

using Vec = Eigen::Matrix<double, Eigen::Dynamic, 1>;
using Mat3 = Eigen::Matrix3d;
using Vec3 = Eigen::Vector3d;

PropagationMode parse_mode(const std::string& mode) {
    if (mode == "envelope") return PropagationMode::envelope;
    if (mode == "covariance") return PropagationMode::covariance;
    detail::throw_invalid("mode must be 'envelope' or 'covariance', got '", mode, "'");
}

ErrorSource parse_source(const std::string& name) {
    for (int i = 0; i < error_source_count; ++i)
        if (name == error_source_name(static_cast<ErrorSource>(i))) return static_cast<ErrorSource>(i);
    detail::throw_invalid("unknown error source '", name, "'");
}

PropagationOptionsd options(double t_end, double dt, std::size_t stride) {
    PropagationOptionsd o;
    o.t_end = t_end;
    o.dt = dt;
    o.output_stride = stride;
    return o;
}

py::dict sample_dict(const TrajectorySample<double>& s) {
    py::dict d;
    d["C_gb"] = s.C_gb;
    d["f_b"] = s.f_b;
    d["omega_b"] = s.omega_b;
    return d;
}

// A writable numpy view of a fixed-size member (s.gyro_arw[2] = ... changes the object).
template <typename M>
void vector_property(py::class_<SensorErrorsd>& c, const char* name, M SensorErrorsd::*member, const char* doc) {
    c.def_property(
        name, [member](SensorErrorsd& s) -> typename std::remove_reference_t<decltype(std::declval<SensorErrorsd&>().*member)>& {
            return s.*member;
        },
        [member](SensorErrorsd& s, const M& v) { s.*member = v; }, py::return_value_policy::reference_internal, doc);
}

}  // namespace

void bind_error_model(py::module_& m) {
    py::enum_<ScaleFactorInput>(m, "ScaleFactorInput", "What the accelerometer scale-factor error multiplies.")
        .value("specific_force", ScaleFactorInput::specific_force, "the whole sensed specific force f_b (default)")
        .value("kinematic_acceleration", ScaleFactorInput::kinematic_acceleration,
               "the kinematic acceleration f_b + C_gb^T g_g (the paper scenario)");

    m.def("error_source_names", [] {
        std::vector<std::string> out;
        for (int i = 0; i < error_source_count; ++i) out.emplace_back(error_source_name(static_cast<ErrorSource>(i)));
        return out;
    }, "Names of the 16 sensor error sources, in budget order.");

    // ---- trajectories ----
    py::class_<Trajectoryd>(m, "Trajectory",
                            "Trajectory sampled by the error model: C_gb(t), f_b(t) (m/s^2), omega_b(t) (rad/s).")
        .def("sample", [](const Trajectoryd& t, double time) { return sample_dict(t.sample(time)); }, py::arg("t"),
             "dict with C_gb (3x3), f_b (3,) in m/s^2 and omega_b (3,) in rad/s at time t (s).")
        .def_property_readonly("t_begin", &Trajectoryd::t_begin, "first time, s")
        .def_property_readonly("t_end", &Trajectoryd::t_end, "last time, s (inf for analytic trajectories)")
        .def_property_readonly("gravity", &Trajectoryd::gravity, "gravity magnitude g, m/s^2 (vector (0, -g, 0))");

    py::class_<PaperTrajectoryd, Trajectoryd>(m, "PaperTrajectory",
                                              "The article's scenario (MODEL.md section 4): C_gb = I, omega_b = 0, "
                                              "f_b = (-0.5, 0.1 + g, 0) m/s^2.")
        .def(py::init<double>(), py::arg("g") = standard_gravity)
        .def_static("velocity_g", &PaperTrajectoryd::velocity_g, py::arg("t"), "velocity at t (s), m/s")
        .def_property_readonly_static("acceleration_g", [](py::object) { return PaperTrajectoryd::acceleration_g(); },
                                      "kinematic acceleration (-0.5, 0.1, 0) m/s^2");

    py::class_<LevelFlightTrajectory<double>, Trajectoryd>(m, "LevelFlightTrajectory",
                                                           "Straight and level flight: C_gb = R_y(yaw), f_b = (0, g, 0).")
        .def(py::init<double, double, double>(), py::arg("speed"), py::arg("yaw") = 0.0, py::arg("g") = standard_gravity)
        .def_property_readonly("speed", &LevelFlightTrajectory<double>::speed, "m/s")
        .def_property_readonly("yaw", &LevelFlightTrajectory<double>::yaw, "rad")
        .def_property_readonly("velocity_g", &LevelFlightTrajectory<double>::velocity_g, "m/s");

    py::class_<CoordinatedTurnTrajectory<double>, Trajectoryd>(
        m, "CoordinatedTurnTrajectory", "Coordinated level turn at speed V (m/s) and turn rate (rad/s, + = left).")
        .def(py::init<double, double, double, double>(), py::arg("speed"), py::arg("turn_rate"), py::arg("yaw0") = 0.0,
             py::arg("g") = standard_gravity)
        .def_property_readonly("bank", &CoordinatedTurnTrajectory<double>::bank, "bank angle, rad")
        .def_property_readonly("turn_rate", &CoordinatedTurnTrajectory<double>::turn_rate, "rad/s")
        .def_property_readonly("speed", &CoordinatedTurnTrajectory<double>::speed, "m/s")
        .def("velocity_g", &CoordinatedTurnTrajectory<double>::velocity_g, py::arg("t"), "m/s");

    py::class_<SampledTrajectoryd, Trajectoryd>(m, "SampledTrajectory",
                                                "Trajectory from samples: slerp for attitude, linear otherwise.")
        .def_static("from_quaternions", &SampledTrajectoryd::from_quaternions, py::arg("t"), py::arg("q_wxyz"),
                    py::arg("f_b"), py::arg("omega_b"), py::arg("g") = standard_gravity)
        .def_static("from_matrices", &SampledTrajectoryd::from_matrices, py::arg("t"), py::arg("C_gb"), py::arg("f_b"),
                    py::arg("omega_b"), py::arg("g") = standard_gravity)
        .def_static("from_euler", &SampledTrajectoryd::from_euler, py::arg("t"), py::arg("yaw_pitch_roll"),
                    py::arg("f_b"), py::arg("omega_b"), py::arg("g") = standard_gravity)
        .def("__len__", &SampledTrajectoryd::size);

    // ---- sensor errors ----
    py::class_<SensorErrorsd> se(m, "SensorErrors", "Sensor errors in SI units, body axes; every field is zero by default.");
    se.def(py::init<>());
    vector_property(se, "accel_scale_factor", &SensorErrorsd::accel_scale_factor, "dK, 3x3, dimensionless");
    vector_property(se, "accel_misalignment", &SensorErrorsd::accel_misalignment, "M_a, 3x3 off-diagonal, rad");
    vector_property(se, "accel_bias", &SensorErrorsd::accel_bias, "constant bias, m/s^2");
    vector_property(se, "accel_bias_instability", &SensorErrorsd::accel_bias_instability, "B, m/s^2");
    vector_property(se, "accel_trend", &SensorErrorsd::accel_trend, "rate ramp R, m/s^3");
    vector_property(se, "accel_vrw", &SensorErrorsd::accel_vrw, "velocity random walk, m/s/sqrt(s)");
    vector_property(se, "accel_rrw", &SensorErrorsd::accel_rrw, "rate random walk K, m/s^2/sqrt(s)");
    vector_property(se, "accel_quantization", &SensorErrorsd::accel_quantization, "Q, m/s");
    vector_property(se, "gyro_scale_factor", &SensorErrorsd::gyro_scale_factor, "dC, 3x3, dimensionless");
    vector_property(se, "gyro_misalignment", &SensorErrorsd::gyro_misalignment, "M_g, 3x3 off-diagonal, rad");
    vector_property(se, "gyro_bias", &SensorErrorsd::gyro_bias, "constant drift, rad/s");
    vector_property(se, "gyro_bias_instability", &SensorErrorsd::gyro_bias_instability, "B, rad/s");
    vector_property(se, "gyro_trend", &SensorErrorsd::gyro_trend, "rate ramp R, rad/s^2");
    vector_property(se, "gyro_arw", &SensorErrorsd::gyro_arw, "angle random walk, rad/sqrt(s)");
    vector_property(se, "gyro_rrw", &SensorErrorsd::gyro_rrw, "rate random walk K, rad/s/sqrt(s)");
    vector_property(se, "gyro_quantization", &SensorErrorsd::gyro_quantization, "Q, rad");
    se.def_readwrite("accel_scale_factor_input", &SensorErrorsd::accel_scale_factor_input,
                     "what dK and M_a multiply (ScaleFactorInput)")
        .def("validate", &SensorErrorsd::validate, "raise ValueError naming the first invalid field")
        .def("only", [](const SensorErrorsd& s, const std::string& src, double k) { return s.only(parse_source(src), k); },
             py::arg("source"), py::arg("factor") = 1.0, "copy keeping only one source (scaled)")
        .def("scaled", [](const SensorErrorsd& s, const std::string& src, double k) { return s.scaled(parse_source(src), k); },
             py::arg("source"), py::arg("factor"), "copy with one source multiplied by factor")
        .def("is_zero", [](const SensorErrorsd& s, const std::string& src) { return s.source_is_zero(parse_source(src)); },
             py::arg("source"))
        .def("copy", [](const SensorErrorsd& s) { return SensorErrorsd(s); })
        .def(py::pickle([](const SensorErrorsd& s) {
                 py::list l;
                 for (int i = 0; i < error_source_count; ++i) l.append(s.source_matrix(static_cast<ErrorSource>(i)));
                 return py::make_tuple(l, static_cast<int>(s.accel_scale_factor_input));
             },
             [](py::tuple t) {
                 SensorErrorsd s;
                 py::list l = t[0];
                 for (int i = 0; i < error_source_count; ++i) {
                     const auto src = static_cast<ErrorSource>(i);
                     const Mat3 M = l[static_cast<std::size_t>(i)].cast<Mat3>();
                     switch (src) {
                         case ErrorSource::accel_scale_factor: s.accel_scale_factor = M; break;
                         case ErrorSource::accel_misalignment: s.accel_misalignment = M; break;
                         case ErrorSource::gyro_scale_factor: s.gyro_scale_factor = M; break;
                         case ErrorSource::gyro_misalignment: s.gyro_misalignment = M; break;
                         case ErrorSource::accel_bias: s.accel_bias = M.diagonal(); break;
                         case ErrorSource::accel_bias_instability: s.accel_bias_instability = M.diagonal(); break;
                         case ErrorSource::accel_trend: s.accel_trend = M.diagonal(); break;
                         case ErrorSource::accel_vrw: s.accel_vrw = M.diagonal(); break;
                         case ErrorSource::accel_rrw: s.accel_rrw = M.diagonal(); break;
                         case ErrorSource::accel_quantization: s.accel_quantization = M.diagonal(); break;
                         case ErrorSource::gyro_bias: s.gyro_bias = M.diagonal(); break;
                         case ErrorSource::gyro_bias_instability: s.gyro_bias_instability = M.diagonal(); break;
                         case ErrorSource::gyro_trend: s.gyro_trend = M.diagonal(); break;
                         case ErrorSource::gyro_arw: s.gyro_arw = M.diagonal(); break;
                         case ErrorSource::gyro_rrw: s.gyro_rrw = M.diagonal(); break;
                         case ErrorSource::gyro_quantization: s.gyro_quantization = M.diagonal(); break;
                     }
                 }
                 s.accel_scale_factor_input = static_cast<ScaleFactorInput>(t[1].cast<int>());
                 return s;
             }));

    m.def("paper_sensor_errors", &paper_sensor_errors<double>, "The article's sensor errors (MODEL.md sections 2, 4), SI.");

    // ---- propagation ----
    m.def(
        "propagate",
        [](const Trajectoryd& traj, const SensorErrorsd& s, double t_end, double dt, const std::string& mode,
           std::size_t stride) {
            Propagationd p;
            const PropagationMode md = parse_mode(mode);
            {
                py::gil_scoped_release release;
                p = propagate(traj, s, options(t_end, dt, stride), md);
            }
            return py::make_tuple(p.t, p.x, p.P_end);
        },
        py::arg("trajectory"), py::arg("sensor"), py::arg("t_end"), py::arg("dt"), py::arg("mode"), py::arg("stride") = 1,
        "-> (t (n,), x (n, 9), P_end (9, 9)). Low level: use allanins.propagate().");

    m.def(
        "error_budget",
        [](const Trajectoryd& traj, const SensorErrorsd& s, double t_end, double dt, const std::string& mode,
           const Vec& times) {
            ErrorBudgetd b;
            const PropagationMode md = parse_mode(mode);
            {
                py::gil_scoped_release release;
                b = error_budget(traj, s, options(t_end, dt, 1), md, times);
            }
            std::vector<std::string> names;
            for (ErrorSource src : b.sources) names.emplace_back(error_source_name(src));
            return py::make_tuple(names, b.contribution, b.sum, b.rss, b.total);
        },
        py::arg("trajectory"), py::arg("sensor"), py::arg("t_end"), py::arg("dt"), py::arg("mode"), py::arg("times"),
        "-> (sources, contributions [len x (times, 9)], sum, rss, total). Low level: use Propagation.budget().");

    m.def(
        "error_allowance",
        [](const Trajectoryd& traj, const SensorErrorsd& s, double t_end, double dt, const std::string& mode,
           double T, double limit, const Vec3& weights) {
            ErrorAllowanced a;
            const PropagationMode md = parse_mode(mode);
            {
                py::gil_scoped_release release;
                a = error_allowance(traj, s, options(t_end, dt, 1), md, T, limit, weights);
            }
            std::vector<std::string> names;
            for (ErrorSource src : a.sources) names.emplace_back(error_source_name(src));
            return py::make_tuple(names, a.factor, a.current, a.common_factor);
        },
        py::arg("trajectory"), py::arg("sensor"), py::arg("t_end"), py::arg("dt"), py::arg("mode"), py::arg("time"),
        py::arg("limit"), py::arg("weights"),
        "-> (sources, factors, current, common_factor). Low level: use allanins.allowance().");

    m.def(
        "monte_carlo",
        [](const Trajectoryd& traj, const SensorErrorsd& s, double t_end, double dt, std::size_t runs,
           std::uint64_t seed, const Vec& times) {
            MonteCarloResultd r;
            {
                py::gil_scoped_release release;
                r = monte_carlo(traj, s, options(t_end, dt, 1), runs, seed, times);
            }
            return py::make_tuple(r.mean, r.sigma, r.final_states);
        },
        py::arg("trajectory"), py::arg("sensor"), py::arg("t_end"), py::arg("dt"), py::arg("runs"), py::arg("seed"),
        py::arg("times"), "-> (mean, sigma, final_states). Low level: use allanins.monte_carlo().");

    m.def(
        "propagate_increments",
        [](const Trajectoryd& traj, double t_end, double dt,
           const Eigen::Ref<const Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>>& dtheta_b,
           const Eigen::Ref<const Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>>& dv_b) {
            const PropagationOptionsd o = options(t_end, dt, 1);
            StateHistory<double> x(static_cast<Eigen::Index>(o.steps() + 1), 9);
            {
                py::gil_scoped_release release;
                propagate_increments(traj, o, dtheta_b, dv_b,
                                     [&](std::size_t k, double, const Vector9d& v) { x.row(Eigen::Index(k)) = v.transpose(); });
            }
            return x;
        },
        py::arg("trajectory"), py::arg("t_end"), py::arg("dt"), py::arg("dtheta_b"), py::arg("dv_b"),
        "Response (n+1, 9) to per-tick angle (rad) and velocity (m/s) increment errors (n, 3), body axes.");
}

}  // namespace allanins::python
