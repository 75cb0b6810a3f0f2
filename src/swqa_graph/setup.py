from setuptools import setup

package_name = "swqa_graph"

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
    description="Shared ROS 2 glue of the SWQA graph: topics and QoS, conversions, scenario parameters, spin loop, scenario runner.",
    license="Apache-2.0",
    entry_points={"console_scripts": []},
)
