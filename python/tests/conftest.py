import os
import sys

# The package in the build tree (CTest sets PYTHONPATH); the test data of the C++ tests.
DATA = os.environ.get("EVOMESH_TEST_DATA", os.path.join(os.path.dirname(__file__), "..", "..", "tests", "data"))
COMMAND = os.environ.get("EVOMESH_COMMAND", "evomesh")
