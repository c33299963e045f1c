# Placeholder: the synthetic camera library (urushi::synth) and the fixture generator arrive here.
