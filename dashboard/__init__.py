"""The dashboard's shared UI code: colours and labels, plotly figure builders, cached calls into hevcore, the
selectors and the view state kept in the URL. Pages import from here; hevcore never imports this package.

``style`` and ``figures`` are plain Python (no streamlit) so they can be tested and reused outside the app;
``compute``, ``view`` and ``layout`` use streamlit.
"""
