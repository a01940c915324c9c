"""modelDescription.xml (FMI 2.0) of the variables of ``_variables``: units, the capability flags of the
kind, and a ModelStructure consistent with causality, variability and initial."""
from __future__ import annotations

import math
import xml.etree.ElementTree as ET

from .. import __version__


def real_text(v: float) -> str:
    """An xs:double: the shortest repr that reads back the same double, INF / -INF for infinities."""
    if math.isinf(v):
        return "INF" if v > 0 else "-INF"
    return repr(float(v))


def model_description(variables, *, identifier: str, model_name: str, description: str, guid: str, kind: str,
                      step: float) -> bytes:
    """The XML of an FMU of ``kind`` ("cs" or "me") with ``variables`` (``_variables.Variable``)."""
    root = ET.Element("fmiModelDescription", {
        "fmiVersion": "2.0", "modelName": model_name, "guid": guid, "description": description,
        "generationTool": f"quadcopter {__version__} (quadcopter.fmu)", "variableNamingConvention": "structured",
        "numberOfEventIndicators": "1" if kind == "me" else "0",
    })
    common = {"modelIdentifier": identifier, "canGetAndSetFMUstate": "false", "canSerializeFMUstate": "false",
              "providesDirectionalDerivative": "false", "canNotUseMemoryManagementFunctions": "true"}
    if kind == "cs":
        ET.SubElement(root, "CoSimulation", {**common, "canHandleVariableCommunicationStepSize": "true",
                                             "canInterpolateInputs": "false", "maxOutputDerivativeOrder": "0"})
    else:
        ET.SubElement(root, "ModelExchange", {**common, "completedIntegratorStepNotNeeded": "false"})
    units = ET.SubElement(root, "UnitDefinitions")
    for unit in sorted({v.unit for v in variables}):
        ET.SubElement(units, "Unit", {"name": unit})
    cats = ET.SubElement(root, "LogCategories")
    ET.SubElement(cats, "Category", {"name": "logStatusError", "description": "Errors (always reported)"})
    ET.SubElement(cats, "Category", {"name": "logAll", "description": "Everything (with debug logging on)"})
    ET.SubElement(root, "DefaultExperiment", {"startTime": "0.0", "stopTime": "10.0", "stepSize": real_text(step)})

    mv = ET.SubElement(root, "ModelVariables")
    index = {}  # name -> the 1-based ScalarVariable index
    for i, v in enumerate(variables, start=1):
        index[v.name] = i
        attrs = {"name": v.name, "valueReference": str(v.vr), "description": v.description,
                 "causality": v.causality, "variability": v.variability}
        if v.initial is not None:
            attrs["initial"] = v.initial
        sv = ET.SubElement(mv, "ScalarVariable", attrs)
        real = {"unit": v.unit}
        if v.derivative is not None:
            real["derivative"] = str(index[v.derivative])
        if v.start is not None:
            real["start"] = real_text(v.start)
        ET.SubElement(sv, "Real", real)

    ms = ET.SubElement(root, "ModelStructure")
    outputs = ET.SubElement(ms, "Outputs")
    for v in variables:
        if v.causality == "output":
            ET.SubElement(outputs, "Unknown", {"index": str(index[v.name])})
    ders = ET.SubElement(ms, "Derivatives")
    for v in variables:
        if v.derivative is not None:
            ET.SubElement(ders, "Unknown", {"index": str(index[v.name])})
    # Initial unknowns: the outputs and derivatives the FMU calculates (the states are given: exact).
    init = ET.SubElement(ms, "InitialUnknowns")
    for v in variables:
        if v.initial == "calculated" and (v.causality == "output" or v.derivative is not None):
            ET.SubElement(init, "Unknown", {"index": str(index[v.name])})
    ET.indent(root)
    return b'<?xml version="1.0" encoding="UTF-8"?>\n' + ET.tostring(root, encoding="utf-8") + b"\n"
