"""gearframe explorer — serve with ``gearframe dashboard [FILE]`` or
``panel serve dashboards/explorer.py [--args FILE]`` (binds to localhost by default).

A thin entry: the page is built by :func:`gearframe.dashboard.serve.servable_page`,
which ships inside the package. Every resource is served by the Panel server
itself (no CDN, no web font), so the page works on closed networks.
"""

import sys

from gearframe.dashboard.serve import servable_page

servable_page(sys.argv[1:])
