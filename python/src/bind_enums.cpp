// Every C++ enum that crosses into Python, bound once, before the functions and results that name them.
//
// Each is a pybind11 enum that also stands for its name, as allantools users and sensor files write it:
// - constructible from the name, Statistic("oadev"), and implicitly converted from a str wherever a
//   bound function takes the enum (the Python edge checks the name first, allanins._checks.enum_value,
//   so that a wrong one gets a message listing the names rather than pybind11's signature dump);
// - equal to its name and hashed as it, so Statistic.oadev == "oadev" and a dict keyed by names finds
//   it (the results return the enum; code written against the strings they used to return still works);
// - str() is the name (as Python's StrEnum), repr() says the type.
#include <pybind11/pybind11.h>

#include <string>

#include "allanins/aided.hpp"
#include "allanins/allan.hpp"
#include "allanins/detail/simd.hpp"
#include "allanins/error_dynamics.hpp"
#include "allanins/noise_model.hpp"
#include "allanins/propagation.hpp"
#include "allanins/sensor_errors.hpp"
#include "allanins/sensor_errors_from_fit.hpp"
#include "allanins/tau_grid.hpp"
#include "allanins/units.hpp"
#ifdef ALLANINS_HAVE_SPECTRAL
#include "allanins/spectral.hpp"
#endif
#include "bind_common.hpp"

namespace py = pybind11;

namespace allanins::python {
namespace {

// The member of `cls` named `name`, or a ValueError that lists the names.
py::object member_named(py::handle cls, const std::string& name) {
    py::dict members = cls.attr("__members__");
    if (members.contains(name)) return members[py::str(name)];
    std::string names;
    for (auto item : members) names += (names.empty() ? "'" : ", '") + item.first.cast<std::string>() + "'";
    throw py::value_error(cls.attr("__name__").cast<std::string>() + " has no member '" + name + "'; its members: " +
                          names);
}

// The name protocol of an enum class: str() is the name, hashed as the name, equal to its name and to
// the same member. Not a template: one set of wrappers serves every enum (instantiating these four per
// enum type cost most of this unit's compile time). Set, not def(): def() would chain them behind
// pybind11's own __eq__ / __hash__, which answer first.
void add_name_methods(py::handle cls) {
    auto method = [cls](const char* name, auto&& f) { cls.attr(name) = py::cpp_function(f, py::is_method(cls), py::name(name)); };
    method("__str__", [](py::object self) { return self.attr("name").cast<std::string>(); });
    method("__hash__", [](py::object self) -> py::ssize_t { return py::hash(self.attr("name")); });
    method("__eq__", [](py::object self, py::object other) -> py::object {
        if (py::isinstance<py::str>(other)) return py::bool_(self.attr("name").cast<std::string>() == other.cast<std::string>());
        if (py::isinstance(other, py::type::handle_of(self))) return py::bool_(self.attr("value").equal(other.attr("value")));
        return py::reinterpret_borrow<py::object>(Py_NotImplemented);
    });
    method("__ne__", [](py::object self, py::object other) -> py::object {
        py::object eq = self.attr("__eq__")(other);
        if (eq.is(py::reinterpret_borrow<py::object>(Py_NotImplemented))) return eq;
        return py::bool_(!eq.cast<bool>());
    });
}

template <typename E>
py::enum_<E>& named(py::enum_<E>& e) {
    py::handle cls = e;
    e.def(py::init([cls](const std::string& s) { return member_named(cls, s).cast<E>(); }), py::arg("name"),
          "The member named `name`.");
    add_name_methods(cls);
    py::implicitly_convertible<py::str, E>();
    return e;
}

}  // namespace

void bind_enums(py::module_& m) {
    {
        py::enum_<Statistic> e(m, "Statistic",
                               "The Allan-family statistics (allan.hpp) and the total, Theo and time-error ones "
                               "(total.hpp).");
        e.value("adev", Statistic::adev, "Allan deviation (non-overlapping)")
            .value("oadev", Statistic::oadev, "overlapping Allan deviation")
            .value("mdev", Statistic::mdev, "modified Allan deviation")
            .value("tdev", Statistic::tdev, "time deviation")
            .value("hdev", Statistic::hdev, "Hadamard deviation (non-overlapping)")
            .value("ohdev", Statistic::ohdev, "overlapping Hadamard deviation")
            .value("totdev", Statistic::totdev, "total deviation")
            .value("mtotdev", Statistic::mtotdev, "modified total deviation")
            .value("ttotdev", Statistic::ttotdev, "time total deviation")
            .value("htotdev", Statistic::htotdev, "Hadamard total deviation")
            .value("theo1", Statistic::theo1, "Theo1 deviation")
            .value("theobr", Statistic::theobr, "bias-removed Theo1 deviation")
            .value("theoh", Statistic::theoh, "TheoH: Allan or Hadamard deviation, then TheoBR")
            .value("mtie", Statistic::mtie, "maximum time interval error")
            .value("tierms", Statistic::tierms, "time interval error rms");
        named(e);
    }
    {
        py::enum_<DataType> e(m, "DataType",
                              "What the samples are: rates (rad/s, m/s^2), increments per tick (rad, m/s: the "
                              "IMU's dtheta, dv), or phase (the integral of the rate, rad or m/s).");
        e.value("rate", DataType::rate).value("increment", DataType::increment).value("phase", DataType::phase);
        named(e);
    }
    {
        py::enum_<TauSpec::Kind> e(m, "TauGrid", "The kinds of tau grid (tau_grid.hpp).");
        e.value("octave", TauSpec::Kind::octave, "m = 1, 2, 4, ...")
            .value("decade", TauSpec::Kind::decade, "m = 1, 2, 4, 10, 20, 40, ...")
            .value("per_decade", TauSpec::Kind::per_decade, "a number of log-spaced points per decade")
            .value("all", TauSpec::Kind::all, "every m")
            .value("list", TauSpec::Kind::list, "the given taus");
        named(e);
    }
    {
        py::enum_<PropagationMode> e(m, "PropagationMode", "How the error model is propagated (propagation.hpp).");
        e.value("envelope", PropagationMode::envelope, "the article's deterministic envelope")
            .value("covariance", PropagationMode::covariance, "the true 1-sigma");
        named(e);
    }
    {
        py::enum_<ErrorModel> e(m, "ErrorModel", "The SINS error models (error_dynamics.hpp).");
        e.value("article", ErrorModel::article, "the article's flat, non-rotating frame")
            .value("local_level", ErrorModel::local_level, "NED on WGS-84 with Earth rate and Schuler feedback");
        named(e);
    }
    {
        py::enum_<VerticalChannel> e(m, "VerticalChannel", "The local-level model's vertical channel.");
        e.value("free", VerticalChannel::free, "pure inertial (unstable)")
            .value("baro", VerticalChannel::baro, "damped by a barometric altimeter")
            .value("held", VerticalChannel::held, "held at zero by an external height source");
        named(e);
    }
    {
        py::enum_<AidingKind> e(m, "AidingKind", "The aiding measurements of the aided covariance analysis (aided.hpp).");
        e.value("gnss_position", AidingKind::gnss_position, "GNSS position of an antenna (lever arm), NED, m")
            .value("ned_velocity", AidingKind::ned_velocity, "NED velocity, m/s")
            .value("baro_altitude", AidingKind::baro_altitude, "barometric altitude, m")
            .value("heading", AidingKind::heading, "heading (magnetometer, dual-antenna GNSS), rad")
            .value("zero_velocity", AidingKind::zero_velocity, "zero velocity at rest (ZUPT), m/s")
            .value("zero_angular_rate", AidingKind::zero_angular_rate, "zero angular rate at rest, rad/s");
        named(e);
    }
    {
        py::enum_<ErrorSource> e(m, "ErrorSource", "The sixteen sensor error sources of the budget (sensor_errors.hpp).");
        for (int i = 0; i < error_source_count; ++i) {
            const auto s = static_cast<ErrorSource>(i);
            e.value(error_source_name(s), s);
        }
        named(e);
    }
    {
        py::enum_<ScaleFactorInput> e(m, "ScaleFactorInput", R"doc(What the accelerometer scale-factor error multiplies.

``SensorErrors.accel_scale_factor_input``; every argument that takes it also takes its name.

Attributes
----------
specific_force
    The whole sensed specific force f_b (the default; what a real accelerometer's scale factor does).
kinematic_acceleration
    The kinematic acceleration a_b = f_b + C_gb^T g_g (the article's scenario).

Examples
--------
>>> allanins.ScaleFactorInput.kinematic_acceleration == "kinematic_acceleration"
True
>>> allanins.paper_scenario().sensor.accel_scale_factor_input == "kinematic_acceleration"
True
)doc");
        e.value("specific_force", ScaleFactorInput::specific_force, "the whole sensed specific force f_b (default)")
            .value("kinematic_acceleration", ScaleFactorInput::kinematic_acceleration,
                   "the kinematic acceleration a_b = f_b + C_gb^T g_g (the paper scenario)");
        named(e);
    }
    {
        py::enum_<UnresolvedTerms> e(m, "UnresolvedTerms",
                                     "How a fit's unresolved terms enter the sensor errors (sensor_errors_from_fit.hpp).");
        e.value("bound", UnresolvedTerms::bound, "at their upper bound (conservative; the default)")
            .value("zero", UnresolvedTerms::zero, "as zero (only what the record resolves)");
        named(e);
    }
    {
        py::enum_<Sensor> e(m, "Sensor", "The kind of inertial sensor of a channel.");
        e.value("gyro", Sensor::gyro).value("accel", Sensor::accel);
        named(e);
    }
    {
        py::enum_<NoiseTerm> e(m, "NoiseTerm",
                               "The five Allan noise terms: Q quantization, N white (ARW / VRW), B bias "
                               "instability, K rate random walk, R rate ramp.");
        e.value("Q", NoiseTerm::Q).value("N", NoiseTerm::N).value("B", NoiseTerm::B).value("K", NoiseTerm::K)
            .value("R", NoiseTerm::R);
        named(e);
    }
    {
        py::enum_<ComponentKind> e(m, "ComponentKind", "The extra components of a noise model (noise_model.hpp).");
        e.value("gauss_markov", ComponentKind::gauss_markov, "first-order Gauss-Markov process")
            .value("sinusoid", ComponentKind::sinusoid, "sinusoid");
        named(e);
    }
    {
        py::enum_<SimdLevel> e(m, "SimdLevel", "The instruction set of the Allan kernels.");
        e.value("baseline", SimdLevel::baseline, "portable x86-64 (or another architecture)")
            .value("avx2", SimdLevel::avx2)
            .value("avx512", SimdLevel::avx512);
        named(e);
    }
#ifdef ALLANINS_HAVE_SPECTRAL
    {
        py::enum_<Detrend> e(m, "Detrend", "What the PSD removes from each segment (spectral.hpp).");
        e.value("none", Detrend::none).value("mean", Detrend::mean).value("linear", Detrend::linear);
        named(e);
    }
#endif
}

}  // namespace allanins::python
