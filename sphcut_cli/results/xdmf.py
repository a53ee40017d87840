"""XDMF (version 2) index beside a result file, so that ParaView opens the snapshots of
/fields/<k>/ as a time series of particles (Polyvertex). Only references the HDF5 datasets."""
from pathlib import Path

import h5py

from .atomic import write_text_atomic

HEADER = ('<?xml version="1.0" ?>\n<!DOCTYPE Xdmf SYSTEM "Xdmf.dtd" []>\n'
          '<Xdmf Version="2.0">\n <Domain>\n'
          '  <Grid Name="particles" GridType="Collection" CollectionType="Temporal">\n')
FOOTER = "  </Grid>\n </Domain>\n</Xdmf>\n"


def _item(h5name, path, n, number="Float", precision=8):
    return (f'<DataItem Dimensions="{n}" NumberType="{number}" Precision="{precision}" '
            f'Format="HDF">{h5name}:{path}</DataItem>')


def write_xdmf(h5_path):
    """Write <name>.xdmf next to the HDF5 file h5_path (atomically); returns its path."""
    h5_path = Path(h5_path)
    out = h5_path.with_suffix(".xdmf")
    parts = [HEADER]
    with h5py.File(h5_path, "r") as f:
        for k in sorted(f["fields"], key=int):
            g = f["fields"][k]
            n = g["x"].shape[0]
            base = f"/fields/{k}"
            parts.append(f'   <Grid Name="step{k}" GridType="Uniform">\n'
                         f'    <Time Value="{float(g.attrs["time_s"]):.9g}"/>\n'
                         f'    <Topology TopologyType="Polyvertex" NumberOfElements="{n}"/>\n'
                         f'    <Geometry GeometryType="XY">\n'
                         f'     <DataItem ItemType="Function" Function="JOIN($0, $1)" '
                         f'Dimensions="{n} 2">\n'
                         f'      {_item(h5_path.name, base + "/x", n)}\n'
                         f'      {_item(h5_path.name, base + "/y", n)}\n'
                         f'     </DataItem>\n    </Geometry>\n')
            for name in g:
                if name in ("x", "y"):
                    continue
                ds = g[name]
                number = "Int" if ds.dtype.kind in "iu" else "Float"
                parts.append(f'    <Attribute Name="{name}" AttributeType="Scalar" '
                             f'Center="Node">\n     '
                             f'{_item(h5_path.name, f"{base}/{name}", n, number, ds.dtype.itemsize)}'
                             f'\n    </Attribute>\n')
            parts.append("   </Grid>\n")
    parts.append(FOOTER)
    return write_text_atomic(out, "".join(parts))
