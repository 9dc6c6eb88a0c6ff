# analysis tools come with issue 3
