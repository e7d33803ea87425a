"""The validation of `make validate` (scripts/validate.py), in layers:

    paths      where the FMUs, scenes, references and the page are
    running    the FMPy calls: a scene's run, a run to its end or its stop,
               scene variants, the unit's log lines and ParaView files
    measuring  what is read off a run: extrema, periods, area changes, the
               circular cap, the references of cases.md
    studies    one module per case (hysing, static_droplet, square, modes,
               sessile, spreading, hard_cases, guesses): their runs as table
               rows and the data the plots need
    plotting   the PNGs under docs/validation/
    reporting  docs/validation.md from the template validation.md.in
"""
