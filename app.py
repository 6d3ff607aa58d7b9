"""The dashboard's entry point: ``streamlit run app.py``."""

from pathlib import Path

import streamlit as st

st.set_page_config(page_title="hevcore: hybrid sizing for automated vehicles", layout="wide")
st.title("What motor does an automated car need?")
st.markdown(
    "This tool puts a 2015 Ford Escape 1.6L EcoBoost through real-world city trips, as its drivers drove them and as "
    "an automated car following the same traffic would, and finds the globally optimal way to run it as a P2 "
    "parallel hybrid with 5 to 40 kW motors."
)
st.image(str(Path(__file__).parent / "assets" / "powertrain.svg"), caption="The P2 parallel hybrid powertrain")
