"""gyro_attitude: a reproduction of Grigorie & Sandu, "The Influences of the Gyro Sensors'
Errors on the Attitude Calculus".

Modules
-------
units        unit conversions and constants (DEG, G0, ...)
sensors      the gyro error model, Eq. 1, and Table 1 (data/table1.csv)
attitude     Savage's quaternion attitude algorithm, Eqs. 7-29
experiment   the error experiment of Fig. 4 and the rate profiles that drive it
closed_form  analytic twins of the simulated errors
"""

from . import attitude, closed_form, experiment, sensors, units
from .experiment import simulate
from .sensors import Conventions, ErrorSources, GyroSpec, get_gyro, load_spec, load_table1

__version__ = "0.1.0"

__all__ = ["attitude", "closed_form", "experiment", "sensors", "units", "simulate",
           "Conventions", "ErrorSources", "GyroSpec", "get_gyro", "load_spec", "load_table1"]
