"""swqa_core: installable with colcon (ament_python) or with plain pip."""

from glob import glob

from setuptools import setup

package_name = "swqa_core"

setup(
    name=package_name,
    version="0.1.0",
    packages=[package_name] + [f"{package_name}.{sub}" for sub in (
        "model", "design", "control", "sim", "analysis", "scenario", "cli", "campaign",
        "tuning")],
    data_files=[
        ("share/ament_index/resource_index/packages", ["resource/" + package_name]),
        ("share/" + package_name, ["package.xml"]),
        ("share/" + package_name + "/config", glob("../../config/*.yaml") + glob("../../config/*.xml")),
        ("share/" + package_name + "/config/scenarios", glob("../../config/scenarios/*.yaml")),
        ("share/" + package_name + "/config/campaigns", glob("../../config/campaigns/*.yaml")),
        ("share/" + package_name + "/config/tuning", glob("../../config/tuning/*.yaml")),
    ],
    install_requires=["numpy", "scipy", "PyYAML", "numba"],
    zip_safe=True,
    maintainer="swqa_sil developers",
    maintainer_email="swqa-sil@example.com",
    description="ROS-free model, design and offline simulation of the SWQA take-off.",
    license="Apache-2.0",
    entry_points={"console_scripts": [
        "swqa-reproduce = swqa_core.analysis.reproduce:main",
        "swqa-simulate = swqa_core.cli.simulate:main",
        "swqa-scenario = swqa_core.cli.scenario:main",
        "swqa-campaign = swqa_core.campaign.cli:main",
        "swqa-tune = swqa_core.tuning.cli:main",
    ]},
)
