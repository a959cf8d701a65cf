#include "controller/gain_problem.h"

namespace neurodmc::controller {

GainProblem MakeGainProblem(const Eigen::MatrixXd& dynamic_matrix, const Eigen::VectorXd& gamma,
                            const Eigen::VectorXd& lambda, int prediction_horizon,
                            int control_horizon) {
  const Eigen::Index rows = dynamic_matrix.rows();   // P·ny
  const Eigen::Index moves = dynamic_matrix.cols();  // N·nu
  const Eigen::VectorXd gamma_stacked = gamma.replicate(prediction_horizon, 1);
  const Eigen::VectorXd lambda_stacked = lambda.replicate(control_horizon, 1);
  GainProblem problem;
  problem.matrix.resize(rows + moves, moves);
  problem.matrix.topRows(rows) = gamma_stacked.asDiagonal() * dynamic_matrix;
  problem.matrix.bottomRows(moves) = lambda_stacked.asDiagonal().toDenseMatrix();
  problem.right = Eigen::MatrixXd::Zero(rows + moves, rows);
  problem.right.topRows(rows) = gamma_stacked.asDiagonal().toDenseMatrix();
  return problem;
}

}  // namespace neurodmc::controller
