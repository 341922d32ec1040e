import os
import sys

# calib_synth.py sits next to the tests.
sys.path.insert(0, os.path.dirname(__file__))
