"""The dashboard's shared code; the pages (``app_pages/``, listed in ``site``) only draw. hevcore never imports it.

Frame and choices
    ``site`` (the pages), ``layout`` (title, glossary, key numbers, the guard that turns errors into messages),
    ``glossary``, ``choices`` (choices kept for the session and in the URL), ``selectors`` (driver, trip,
    powertrain, driving), ``library`` (the built-in trips as the selectors list them), ``whatif`` (the what-if
    settings), ``export`` (every figure with its CSV, SVG and PNG downloads).
Cached calls into hevcore
    ``solves`` (optimal solves and twins of the trip pages), ``controller_views`` (the optimum beside a real-time
    controller), ``uploads`` (a user's own log), ``study_results`` (the shipped results), ``recommendation`` (Which
    motor?), ``teaching`` (How it works), ``component_maps`` (Components).
Figures, plain plotly with no streamlit
    ``style`` (the one palette, names, units), ``figures`` (trip, study, controllers, components, recommendation),
    ``teaching_figures``.
Server
    ``warmup`` (the optimiser's kernels loaded or compiled in the background from the server's start).
"""
