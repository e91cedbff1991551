"""Martin & Moyce's (1952) dry dam break: the measured surge front and residual column, dimensionless.

A column ``a`` wide and ``2a`` high released on a dry bed (J. C. Martin and W. J. Moyce, Phil. Trans. R. Soc.
A 244, 1952), as tabulated in open validation suites, which agree within 0.02
(docs/validation/references.md#dam-break).
"""

#: the surge front ``Z = x / a`` at ``T = t sqrt(2 g / a)`` (T = 1.19-3.11: before a 4a tank's far wall)
FRONT_T = (1.19, 1.43, 1.63, 1.83, 1.98, 2.20, 2.32, 2.51, 2.65, 2.83, 2.98, 3.11)
FRONT_Z = (1.44, 1.67, 1.89, 2.11, 2.33, 2.56, 2.78, 3.00, 3.22, 3.44, 3.67, 3.89)

#: the residual column at the wall, ``eta / 2a`` at ``tau = t sqrt(g / a)``
COLUMN_TAU = (0.56, 0.77, 0.93, 1.08, 1.28, 1.46, 1.66, 1.84, 2.00, 2.21, 2.45, 2.70, 3.06, 3.44, 4.20, 5.25)
COLUMN_HEIGHT = (0.94, 0.89, 0.83, 0.78, 0.72, 0.67, 0.61, 0.56, 0.50, 0.44, 0.39, 0.33, 0.28, 0.22, 0.17, 0.11)
