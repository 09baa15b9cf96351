"""Convergence statistics of the thesis (2.8–2.20, Appendix 1): running statistics, P21, PMSMMPM."""
