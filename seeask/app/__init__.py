"""Applications: the command line, the HTTP API and its web page, the ROS 2 node, the benchmark commands."""
