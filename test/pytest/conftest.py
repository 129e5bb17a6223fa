"""Put /work/main/scripts on sys.path so tests can import pdt_synth."""

import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "..", "scripts"))
