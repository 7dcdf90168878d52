"""What jerklib shows: plotly figures, Rerun recordings, the HTML report, output files."""
