// written by the input-validation helper
