"""Time integration of the whole closed loop (plant, actuator lags, observer and controller
states in one state vector)."""
