// placeholder: written by the estimator-suite work
