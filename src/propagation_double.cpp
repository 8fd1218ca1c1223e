// The error model's propagation for double, compiled once (see allanins/config.hpp): the article kernels and
// the generic covariance and envelope of every model (detail), and propagate() over them. The error
// model is split over four translation units (propagation and the rest, double and float) so that the
// heaviest ones build side by side on a small machine.
#include "allanins/error_model.hpp"

namespace allanins {
template ErrorStateSpace<double, 9> article_dynamics<double>(const TrajectorySample<double>&, const Eigen::Matrix<double, 3, 1>&);
template ErrorStateSpace<double, 10> local_level_dynamics<double>(const NavigationSample<double>&, const ModelOptions<double>&);
namespace detail {
ALLANINS_PROPAGATION_INSTANCES(template, double)
ALLANINS_INCREMENTS_INSTANCES(template, double)
template Eigen::MatrixXd ins_expm<Eigen::MatrixXd>(const Eigen::MatrixXd&);
template void ins_van_loan<Eigen::MatrixXd>(const Eigen::MatrixXd&, const Eigen::MatrixXd&, double, Eigen::MatrixXd&,
                                            Eigen::MatrixXd&);
template void ins_van_loan_stiff<Eigen::MatrixXd>(const Eigen::MatrixXd&, const Eigen::MatrixXd&, double,
                                                  Eigen::MatrixXd&, Eigen::MatrixXd&);
}  // namespace detail
ALLANINS_PROPAGATE_INSTANCES(template, double)
}  // namespace allanins
