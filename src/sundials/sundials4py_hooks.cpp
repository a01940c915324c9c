// The sundials4py wheel's static SUNDIALS libraries call seven hooks that its own Python module
// defines (they free the tables of Python callbacks it attaches to SUNDIALS objects). This engine
// attaches none, so there is nothing to free: no-op definitions complete the link. Added to every
// target that links quadcopter::cvode built from the wheel (cmake/dependencies.cmake).
extern "C" {
void SUNContextFunctionTable_Destroy(void*) {}
void SUNLoggerFunctionTable_Destroy(void*) {}
void SUNLinearSolverFunctionTable_Destroy(void*) {}
void SUNNonlinearSolverFunctionTable_Destroy(void*) {}
void SUNDomEigEstimatorFunctionTable_Destroy(void*) {}
void SUNStepperFunctionTable_Destroy(void*) {}
void cvode_user_supplied_fn_table_destroy(void*) {}
}
