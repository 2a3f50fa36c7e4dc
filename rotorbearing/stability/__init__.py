"""Linear stability of the whole multibody model about steady sliding (complex eigenvalues).

:mod:`rotorbearing.stability.linearise` linearises the Exudyn model; the pure eigenvalue
analysis is :mod:`rotorbearing.analysis.complex_modes`; :mod:`rotorbearing.stability.scan`
runs it over speeds and :mod:`rotorbearing.stability.plot` draws the eigenvalues.
"""
