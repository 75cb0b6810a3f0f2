from setuptools import setup

package_name = "swqa_plant"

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
    description="Nonlinear longitudinal SWQA plant (II.1)-(II.2) with disturbance injection and the sim clock.",
    license="Apache-2.0",
    entry_points={"console_scripts": ["plant_node = swqa_plant.plant_node:main"]},
)
