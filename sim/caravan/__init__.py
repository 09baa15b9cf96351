"""Reversing car and caravan, thesis 4.3 and Appendix 2: rig, reference models, env, experiment."""
