#pragma once
// lqr() (analysis/linear_analysis.hpp) is the heaviest template of the module (~40 s of g++ time). Three
// sources call it (bind_analysis.cpp, bind_lqr.cpp through design_hover_lqr, bind_scenarios.cpp
// through Tang & Phelps' controller); declared extern here, only bind_analysis.cpp, which defines
// QCB_ANALYSIS_DEFINE, compiles it. Include this before the headers that call lqr().
#include <Eigen/Core>
#include <quadcopter/analysis/linear_analysis.hpp>

#ifdef QCB_ANALYSIS_DEFINE
#define QCB_ANALYSIS_INSTANTIATION template
#else
#define QCB_ANALYSIS_INSTANTIATION extern template
#endif
QCB_ANALYSIS_INSTANTIATION quadcopter::LqrResult quadcopter::detail::lqr<double>(const Eigen::MatrixXd&,
                                                                                const Eigen::MatrixXd&,
                                                                                const Eigen::MatrixXd&,
                                                                                const Eigen::MatrixXd&);
#undef QCB_ANALYSIS_INSTANTIATION
