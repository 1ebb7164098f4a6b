"""gearframe explorer — serve with ``gearframe dashboard [FILE]`` or
``panel serve dashboards/explorer.py [--args FILE]`` (binds to localhost by default).

Every resource is served by the Panel server itself (no CDN, no web font), so
the page works on closed networks.
"""

import sys

import holoviews as hv
import panel as pn

from gearframe.dashboard import Explorer

pn.extension(notifications=False, sizing_mode="stretch_width")
hv.extension("bokeh", logo=False)

# ``panel serve explorer.py --args FILE`` puts FILE in sys.argv[1:]
_file = next((a for a in sys.argv[1:] if not a.startswith("-")), None)

app = Explorer(file=_file)
app.page().servable(title="gearframe explorer")
