"""Results I/O for the report writers: re-exported from gyro_attitude.results_contract.

The results contract (every result name, the conditions label, reading and writing the
results files) has one home, gyro_attitude.results_contract; this module keeps its file
functions importable where the report writers have always found them.

API
---
FLOAT_FORMAT, atomic_write_text, write_table, read_table, update_marked_block
    See gyro_attitude.results_contract.
"""

from __future__ import annotations

from ..results_contract import (FLOAT_FORMAT, atomic_write_text, read_table,
                                update_marked_block, write_table)

__all__ = ["FLOAT_FORMAT", "atomic_write_text", "write_table", "read_table",
           "update_marked_block"]
