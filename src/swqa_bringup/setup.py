from setuptools import setup

package_name = "swqa_bringup"

setup(
    name=package_name,
    version="0.1.0",
    packages=[package_name],
    data_files=[
        ("share/ament_index/resource_index/packages", ["resource/" + package_name]),
        ("share/" + package_name, ["package.xml"]),
    ],
    install_requires=["setuptools"],
    zip_safe=True,
    maintainer="swqa_sil developers",
    maintainer_email="swqa-sil@example.com",
    description="Scenario runner and analysis tools of the SWQA SIL bench.",
    license="Apache-2.0",
    entry_points={"console_scripts": [
        "swqa-run = swqa_bringup.runner:main",
        "swqa-replay-check = swqa_bringup.replay_check:main",
        "swqa-report = swqa_bringup.report:main",
        "swqa-latency = swqa_bringup.latency_report:main",
        "swqa-compare = swqa_bringup.compare:main",
        "swqa-params = swqa_bringup.params:main",
        "graph_container = swqa_bringup.container:main",
    ]},
)
