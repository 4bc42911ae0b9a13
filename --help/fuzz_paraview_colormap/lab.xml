<ColorMaps><ColorMap name="l" space="Lab">
<Point x="0" o="0" r="0" g="0" b="0"/>
<Point x="1" o="1" r="1" g="1" b="1"/>
</ColorMap></ColorMaps>